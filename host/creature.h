/*
 * creature.h - procedural test shapes with long limbs: a bumpy body with
 * 4 to 8 tapered limbs, some of them bent and some forking, as a closed
 * genus-0 triangle mesh.  These are the shapes a sphere fits worst (the
 * paper's weak case); the seed picks one, the same seed gives the same
 * mesh on every machine that computes IEEE doubles the same way.
 *
 * The surface is the zero set of a smooth union of tapered capsules and an
 * ellipsoid, meshed by marching tetrahedra on a grid (a closed manifold
 * whatever the field), relaxed along the surface, then kept only when it
 * is one piece of genus 0 (otherwise the limbs are drawn again).
 */
#ifndef SGI_CREATURE_H
#define SGI_CREATURE_H

#include <stddef.h>

#include "gim.h"

typedef struct {
    unsigned seed;   /* which creature */
    int resolution;  /* grid cells along the longest side (32 to 400) */
} creature_params;

/* Mesh the creature of p into m (outward oriented).  0, or -1 with a
 * message in err (out of memory, or no genus-0 creature for this seed). */
int creature_make(const creature_params *p, gim_mesh *m, char *err, size_t errlen);

#endif
