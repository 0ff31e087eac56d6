/*
 * fw_protocol.h - the device protocol, shared by the firmware and sgi-flash.
 *
 * Every request is one message: u8 command, u8 sequence, u16 payload
 * length, payload.  Every response: u8 command | 0x80, u8 sequence, u8
 * status, u8 0, u16 payload length, payload.  Little-endian throughout.
 * Over USB: one request per bulk OUT transfer, one response per bulk IN
 * transfer.  docs/PROTOCOL.md describes the whole exchange.
 */
#ifndef FW_PROTOCOL_H
#define FW_PROTOCOL_H

#define FW_VERSION 0x0100
#define FW_MAX_PAYLOAD 1024 /* bytes of payload in one message */
#define FW_REQ_HEADER 4
#define FW_RESP_HEADER 6

enum fw_command {
    FW_CMD_INFO = 0x01,     /* -> the INFO payload below */
    FW_CMD_BEGIN = 0x02,    /* u32 length, u32 crc: erase the inactive slot for a stream */
    FW_CMD_WRITE = 0x03,    /* u32 offset, data: write part of the stream */
    FW_CMD_ACTIVATE = 0x04, /* verify the written stream; make it the active one */
    FW_CMD_DECODE = 0x05,   /* u8 level (255 = finest that fits) [, u8 part (default 0)]
                             * -> the DECODE payload below */
    FW_CMD_READ = 0x06,     /* u32 offset, u16 length -> bytes of the decoded image */
    FW_CMD_ERASE = 0x07     /* u8 slot (0, 1; 255 = both) */
};

enum fw_status {
    FW_OK = 0,
    FW_E_COMMAND = 1,  /* unknown command */
    FW_E_LENGTH = 2,   /* payload of the wrong size */
    FW_E_OFFSET = 3,   /* write or read outside the stream or image */
    FW_E_STATE = 4,    /* no transfer begun, or nothing decoded */
    FW_E_TOO_LARGE = 5, /* stream larger than a slot */
    FW_E_CRC = 6,      /* written data does not match the announced CRC */
    FW_E_INCOMPLETE = 7, /* activate before every byte arrived */
    FW_E_STREAM = 8,   /* not a valid sgi stream */
    FW_E_NO_ACTIVE = 9, /* decode with no active stream */
    FW_E_DECODE = 10,  /* the decoder refused the stream (its status in the payload) */
    FW_E_FLASH = 11,   /* flash read, write or erase failed */
    FW_E_MEMORY = 12,  /* the requested level needs more RAM than the device has */
    FW_E_STREAM_CRC = 13, /* the stream arrived intact but its own CRC fails: corrupt file */
    FW_E_PART = 14     /* decode of a part the stream does not have */
};

/* INFO payload (36 bytes): u16 version, u8 active slot (255: none),
 * u8 state of slot 0 and of slot 1 (0 empty, 1 being written, 2 valid),
 * u8 0, u16 largest grid the RAM decodes, u32 slot capacity,
 * u32 stream length in slot 0 and in slot 1, u32 decoder RAM bytes,
 * u32 bytes of the current transfer received in order, u32 its length,
 * u32 its CRC (a host resumes only a transfer of the same stream).  A
 * transfer cut by a power loss is found again after the restart. */
#define FW_INFO_SIZE 36

/* DECODE payload (60 bytes): u16 grid, u8 level, i8 decoder status,
 * i32 bounding box min[3] and max[3] in coordinate units, u32 CRC-32 of
 * the samples (int32 little-endian, row-major xyz), u32 decode time in
 * device clock ticks (CPU cycles on the Cortex-M; ns in the host build),
 * u32 image bytes (what READ can return), u32 offset_bits[3] and u32
 * scale_bits of the stream header (world = offset + sample * scale),
 * u16 the part decoded and u16 the stream's parts (a stream of several
 * parts or with holes: docs/FORMAT.md, 6; samples in holes hold SGI_HOLE
 * and stay out of the bounding box) */
#define FW_DECODE_SIZE 60
/* a refused DECODE (FW_E_DECODE, FW_E_MEMORY) answers 4 bytes, the
 * decoder's sgi_status in the last */

/* On a serial line (the QEMU device's UART, docs/PROTOCOL.md) each request
 * travels as FW_SERIAL_REQ, u16 length, the request; each response as
 * FW_SERIAL_RESP, u16 length, the response. */
#define FW_SERIAL_REQ 0xA5
#define FW_SERIAL_RESP 0x5A

#endif
