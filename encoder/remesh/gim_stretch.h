/*
 * gim_stretch.h - how evenly a geometry image samples its surface, from the
 * image alone.
 *
 * Every triangle of the image's triangulation (sgi_grid_cell_slash) is taken
 * as the affine map from its domain triangle, in pixel units, to its surface
 * triangle.  Its L2 stretch (Sander et al. 2001) is L2(T)^2 = (G^2 + g^2) / 2
 * from the map's singular values; over the image
 *
 *     L2^2       = sum A_surf(T) L2(T)^2 / sum A_surf(T)
 *     efficiency = (sum A_surf / sum A_dom) / L2^2
 *
 * which is 1 for an isometry up to scale and smaller the more unevenly the
 * samples are spread: an image of efficiency e needs 1/e times the samples
 * of an ideal one for the same worst-case spacing on average.
 */
#ifndef SGI_GIM_STRETCH_H
#define SGI_GIM_STRETCH_H

/* Efficiency of the n x n image xyz (row-major triples); 0 if it has no area. */
double sgi_gim_stretch_efficiency(const float *xyz, int n);

/* The same, and the two factors it is the product of (either pointer may be
 * NULL):
 *
 *     *area  = (sum A_surf / sum A_dom) / (sum A_surf r(T) / sum A_surf)
 *     *shape = efficiency / *area
 *
 * with r(T) = A_surf(T) / A_dom(T) = G g.  *area is 1 when every triangle
 * gets the same share of the surface, whatever its shape; *shape is 1 when
 * every triangle is mapped without anisotropy (G = g), whatever its size. */
double sgi_gim_stretch_parts(const float *xyz, int n, double *area, double *shape);

#endif
