/*
 * sgi_ctx_priors.inc - the initial probabilities of the coder's contexts:
 * part of format version 1, next to the step table (sgi_step_table.inc).
 *
 * Each entry is P(bit = 0) in units of 2^-15 for one context (the layout
 * of decoder/shared/scan.h: 22 node contexts, 36 significance, 18 sign, 8
 * refinement), one table for the low-band packet and one for the detail
 * packets; a context starts from its entry with a count of 4, so that it
 * still adapts quickly (docs/FORMAT.md, 4.1).  16384 is "no prior".
 *
 * Where they come from: they were trained on coded streams when the
 * format was made (commit f231dc6, "trained context priors"); neither the
 * training program nor its data were kept in the repository, so nothing
 * here can say more of them.  The table is fixed by the format now: a
 * change to the contexts retrains it with a program committed beside it,
 * and bumps the format version.
 */
/* [low band packet][context] */
{
    16384, 16384, 14275, 16384, 23345, 16384, 6242, 16384, 16384, 16384, 16384, 16384,
    16384, 16384, 16384, 16384, 16384, 16384, 16384, 16384, 16384, 16384, 8674, 16384,
    13107, 16384, 17096, 16384, 20480, 16384, 23406, 16384, 31744, 16384, 13559, 16384,
    11565, 16384, 7022, 16384, 28389, 16384, 25486, 16384, 13493, 16384, 9362, 16384,
    31676, 16384, 5958, 16384, 27594, 16384, 17408, 16384, 27680, 16384, 7282, 16384,
    4096, 16384, 16384, 16384, 7399, 16384, 15056, 16384, 27949, 16384, 8937, 16384,
    27307, 16384, 27727, 16384, 16384, 16384, 16517, 16384, 21845, 16384, 18527, 16384
},
/* [detail packets][context] */
{
    16384, 16384, 21216, 19885, 21638, 20222, 22409, 20820, 22854, 20580, 23360, 20097,
    20996, 19965, 18737, 19445, 20233, 23016, 18905, 21203, 16384, 16384, 24481, 20825,
    17414, 13080, 24549, 25613, 17983, 19356, 16193, 22061, 17116, 19505, 19201, 23673,
    17596, 10219, 25815, 22283, 19468, 17968, 31029, 19952, 20951, 20514, 29377, 19991,
    20249, 18827, 17477, 18029, 18013, 17012, 7066, 15771, 16894, 15735, 16627, 16329,
    12670, 18577, 20113, 20593, 13762, 13569, 15414, 16775, 20410, 20924, 18109, 14616,
    18178, 18197, 19485, 21947, 22282, 21097, 17080, 17101, 27722, 26909, 20772, 20555
}
