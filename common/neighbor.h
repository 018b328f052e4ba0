/* Neighbour search: cell list + Verlet skin, periodic images, per-particle extents.
 *
 * Pair cut-off: particles i and j are neighbours when |r_ij| < cut_ij = ext_i + ext_j, with
 * r_ij = x_j - x_i taken as the minimum image (susp_domain_min_image) in the periodic
 * directions; only that one image is considered, so callers whose physics needs every image
 * must keep cut_ij < L/2 (contact checks this). Contact uses ext_i = rho_i; lubrication
 * ext_i = (1 + xi_c/2) a_i.
 *
 * Verlet skin: a candidate list of pairs with |r_ij| < ext_i + ext_j + skin is built from a
 * cell list; it stays valid (every true pair is a candidate) as long as for every particle
 *   d_i = |x_i - x_i^build| + max(0, ext_i - ext_i^build) <= skin / 2,
 * because then |r_ij^build| <= |r_ij| + d_i + d_j. susp_neighbor_update rebuilds only when that
 * fails (or n changed), so growing extents (packing inflation) are handled by the same rule.
 * Cells have side >= 2 max(ext) + skin; a periodic direction with fewer than 3 cells loops
 * over each of its cells once (no duplicate images); a non-periodic direction (channel y) is
 * binned over the particles' extent with edge cells clamped.
 *
 * Lifecycle: create -> update (each step) -> pairs / rows -> destroy. Views returned by pairs
 * and rows point into the structure and stay valid until the next update, pairs or rows call.
 */
#ifndef SUSP_NEIGHBOR_H
#define SUSP_NEIGHBOR_H

#include "domain.h"

typedef struct susp_neighbor susp_neighbor;

/* (a) The half pair set: i < j, sorted by i then j. */
typedef struct susp_pair_list {
  long npairs;
  const int *i;       /* [npairs] */
  const int *j;       /* [npairs], j > i */
  const double *r;    /* [npairs][3] minimum-image x_j - x_i */
  const double *dist; /* [npairs] |r| */
} susp_pair_list;

/* (b) Full neighbour rows of the owned particles lo <= i < hi: all j != i, ascending j. */
typedef struct susp_row_list {
  int lo, hi;
  const long *offset; /* [hi-lo+1]: row of particle lo+k is entries offset[k] .. offset[k+1]-1 */
  const int *j;       /* [offset[hi-lo]] neighbour index, ascending within a row */
  const double *r;    /* [offset[hi-lo]][3] minimum-image x_j - x_i */
  const double *dist; /* [offset[hi-lo]] |r| */
} susp_row_list;

typedef struct susp_neighbor_stats {
  long updates;    /* calls to susp_neighbor_update */
  long rebuilds;   /* of which rebuilt the candidate list */
  long candidates; /* candidate pairs (each counted once) at the last build */
  int ncell[3];    /* cells per direction at the last build */
} susp_neighbor_stats;

/* Create a neighbour structure for domain dom with Verlet skin >= 0 (lengths in units of a). */
int susp_neighbor_create(susp_ctx *ctx, const susp_domain *dom, double skin, susp_neighbor **nb);
void susp_neighbor_destroy(susp_neighbor **nb);

/* Take the current positions and extents (copied) and rebuild the candidate list if needed.
 * pos: [n][3], row-major; ext: [n], ext_i >= 0. rebuilt (may be NULL): 1 if it rebuilt.
 * Non-finite positions: SUSP_ERR_NONFINITE; bad extents: SUSP_ERR_INPUT. */
int susp_neighbor_update(susp_neighbor *nb, int n, const double *pos, const double *ext,
                         int *rebuilt);

/* Force the next update to rebuild. */
void susp_neighbor_invalidate(susp_neighbor *nb);

/* (a) The exact half pair set for the positions of the last update (identical to brute force:
 * same pairs, same minimum-image vectors). */
int susp_neighbor_pairs(susp_neighbor *nb, susp_pair_list *out);

/* (b) Full rows for owned particles [lo, hi) (0 <= lo <= hi <= n), for MPI work division:
 * a per-particle sum over a row in order is the same whatever the number of ranks. */
int susp_neighbor_rows(susp_neighbor *nb, int lo, int hi, susp_row_list *out);

/* (c) One-shot query, no skin and no candidate lists: bin pos [n][3] with extents ext [n] and
 * return the exact rows of [lo, hi) only (same content as update + rows). For point clouds
 * where only some points need their neighbours (GMLS targets among many sources). The next
 * susp_neighbor_update rebuilds. */
int susp_neighbor_query(susp_neighbor *nb, int n, const double *pos, const double *ext, int lo,
                        int hi, susp_row_list *out);

susp_neighbor_stats susp_neighbor_stats_get(const susp_neighbor *nb);

#endif
