/* Internals of the lubrication correction and its solve (fcm/lubrication/lub_*.c only). */
#ifndef SUSP_FCM_LUB_IMPL_H
#define SUSP_FCM_LUB_IMPL_H

#include <suitesparse/cholmod.h>

#include "lubrication.h"
#include "neighbor.h"
#include "resistance.h"
#include "wall.h"

#define FCM_LUB_MAX_TABLES 64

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
  double *pe;           /* [pcap][5] pair background strain (basis coordinates) */
  double *wblk;         /* [cap][2][6][6] wall blocks (bottom, top) */
  double *dwall;        /* [cap][2][6] what the wall blocks act on besides u */
  double *wshear;       /* [cap][2][6] shear-coupling loads of each wall (fluid on sphere) */
  double *einf;         /* [cap][5] background strain at each centre (components) */
  double *radius, *ext; /* [cap] */
  /* solver */
  cholmod_common cc;
  int cc_started;
  cholmod_factor *L;
  double *work;            /* GMRES / dense workspace */
  double *uw;              /* [uw_cap][6] saddle route: the last solve's u, its warm start */
  int uw_cap, uw_n, uw_nd; /* particles uw holds, and n, nd of the last solve (uw_n = 0: none) */
  size_t work_cap;
};

double fcm_lub_self_resistance(const fcm_lub *l, int i, int c);
void fcm_lub_solver_free(fcm_lub *l);

#endif
