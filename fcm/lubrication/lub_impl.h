/* Internals of the lubrication correction and its solve (fcm/lubrication/lub_*.c only). */
#ifndef SUSP_FCM_LUB_IMPL_H
#define SUSP_FCM_LUB_IMPL_H

#include <suitesparse/cholmod.h>

#include "lubrication.h"
#include "neighbor.h"
#include "resistance.h"
#include "wall.h"

#define FCM_LUB_MAX_TABLES 64
#define FCM_LUB_B_MOVE 0.1 /* check_b = 0: |b| re-measured after a move of this many radii */
#define FCM_LUB_HSTRIDE 17 /* history entry per particle: x = (u [6], s [5]), then y = K u [6] */
#define FCM_LUB_HIST 7     /* saddle warm-start history entries (up to 6 distinct solve times) */

struct fcm_lub {
  susp_ctx *ctx;
  fcm_lub_params par;
  susp_domain dom;
  double mu;
  susp_neighbor *nb;
  susp_res_twin *twin; /* built on the first table */
  int ntab;
  double tab_lambda[FCM_LUB_MAX_TABLES];
  susp_res_table *tab[FCM_LUB_MAX_TABLES];
  /* walls (channel) */
  int walls, nwall;
  double wall_a[FCM_LUB_MAX_TABLES];
  susp_wall_fcm *wfcm[FCM_LUB_MAX_TABLES];
  susp_wall_table *wex;
  /* configuration of the last update */
  int n, nd, cap, nwall_active;
  long np, pcap;
  double min_gap;
  int *pi, *pj;         /* [pcap] pair members: pi the larger sphere (table sphere 1) */
  double *blk;          /* [pcap][22][22] correction blocks */
  double *pxi;          /* [pcap] the pairs' gaps xi (in K when xi < par.xi_p) */
  double *pe;           /* [pcap][5] pair background strain (basis coordinates) */
  double *wblk;         /* [cap][2][6][6] wall blocks (bottom, top) */
  double *dwall;        /* [cap][2][6] what the wall blocks act on besides u */
  double *wshear;       /* [cap][2][6] shear-coupling loads of each wall (fluid on sphere) */
  double *einf;         /* [cap][5] background strain at each centre (components) */
  double *radius, *ext; /* [cap] */
  /* every-image pair list (lub_image_pairs), used when the pair cut-off reaches half a period */
  long icap;
  int *ii, *ij;  /* [icap] members, ii <= ij */
  double *ir;    /* [icap][3] x_j + n L - x_i for the image shift n */
  double *idist; /* [icap] |ir| */
  /* solver */
  cholmod_common cc;
  int cc_started;
  cholmod_factor *L;
  /* the sparsity pattern L's symbolic analysis was made for (par.factor_reuse): n, nd, walls and
     the sorted pair keys min(i, j) n + max(i, j) */
  long *fkey;         /* [fkey_cap] */
  long fkey_cap, fnp; /* keys held, pairs of that pattern (-1: none analysed) */
  int fn, fnd, fwalls;
  double *work; /* GMRES / dense workspace */
  size_t work_cap;
  /* saddle route warm start (lub_solve.c): the last FCM_LUB_HIST solutions x = (u, s) in solve
     order (oldest first), their solve times, and the positions of the most recent one */
  double *hx;   /* [FCM_LUB_HIST][hcap * 17]: entry k at hx + k hcap 17: x [m + 5n], y = K u [m] */
  double *hpos; /* [hcap][3] */
  double *hslast;          /* [hcap][5]: the last solve's stresslets as returned (basis) */
  double ht[FCM_LUB_HIST]; /* solve times of the entries */
  int hn, hcap, h_n, h_nd; /* entries held, particles per entry, n and nd they belong to */
  /* lean passes (fcm.lubrication_warm_start = lean): the stopping reference |b| measured at the
     last check solve and what drove it there (loads, background strain, wall terms) */
  double bref;     /* 0: none measured */
  double *dref;    /* [hcap][nd + 5 + 12]: load, einf, dwall of that solve */
  double *bpos;    /* [hcap][3]: the positions there (par.check_b = 0: |b| re-measured after a
                      particle moved by more than FCM_LUB_B_MOVE of its radius) */
  int since_check; /* solves since the last check solve */
};

double fcm_lub_self_resistance(const fcm_lub *l, int i, int c);
/* 1 when pair q is in the preconditioner's K (xi < par.xi_p). */
static inline int fcm_lub_in_k(const fcm_lub *l, long q) {
  return l->pxi[q] < l->par.xi_p;
}
/* fcm_lub_apply and fcm_lub_background over the pairs of K alone (and the walls): K u - M_self^-1
 * u and the background loads of the same blocks (the saddle start's near-field loads). */
void fcm_lub_apply_k(const fcm_lub *l, const double *u, double *f);
void fcm_lub_background_k(const fcm_lub *l, double *f0);
void fcm_lub_solver_free(fcm_lub *l);

#endif
