// Trilinos bridge (see trilinos_bridge.h): the one C++ translation unit of susp.
//
// Everything Trilinos throws is caught in the extern "C" functions below and becomes a susp
// error code with the exception's message; no exception crosses into C.
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <new>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include <BelosBlockGmresSolMgr.hpp>
#include <BelosLinearProblem.hpp>
#include <BelosPseudoBlockCGSolMgr.hpp>
#include <BelosPseudoBlockGmresSolMgr.hpp>
#include <BelosTpetraAdapter.hpp>
#include <Ifpack2_Factory.hpp>
#include <MueLu_CreateTpetraPreconditioner.hpp>
#include <Teko_BlockInvDiagonalStrategy.hpp>
#include <Teko_BlockedTpetraOperator.hpp>
#include <Teko_GaussSeidelPreconditionerFactory.hpp>
#include <Teko_InverseFactory.hpp>
#include <Teko_JacobiPreconditionerFactory.hpp>
#include <Teko_SIMPLEPreconditionerFactory.hpp>
#include <Teko_TpetraBlockPreconditioner.hpp>
#include <Teko_TpetraHelpers.hpp>
#include <Teko_Utilities.hpp>
#include <Teuchos_CommHelpers.hpp>
#include <Teuchos_DefaultMpiComm.hpp>
#include <Teuchos_LAPACK.hpp>
#include <Teuchos_ParameterList.hpp>
#include <Thyra_TpetraLinearOp.hpp>
#include <Thyra_TpetraVectorSpace.hpp>
#include <Tpetra_Core.hpp>
#include <Tpetra_CrsMatrix.hpp>
#include <Tpetra_Import.hpp>
#include <Tpetra_MultiVector.hpp>

extern "C" {
#include "trilinos_bridge.h"
}

namespace {

// The types Debian's Trilinos 13.2 instantiated (DEPENDENCIES.md): anything else would
// instantiate the templates here.
using SC = double;
using LO = int;
using GO = long long;
using NO = Tpetra::Map<LO, GO>::node_type;
using map_type = Tpetra::Map<LO, GO, NO>;
using crs_type = Tpetra::CrsMatrix<SC, LO, GO, NO>;
using mv_type = Tpetra::MultiVector<SC, LO, GO, NO>;
using op_type = Tpetra::Operator<SC, LO, GO, NO>;
using row_type = Tpetra::RowMatrix<SC, LO, GO, NO>;
using problem_type = Belos::LinearProblem<SC, mv_type, op_type>;
using belos_solver = Belos::SolverManager<SC, mv_type, op_type>;
using Teuchos::RCP;
using Teuchos::rcp;

static_assert(std::is_same<GO, Teko::GO>::value, "Teko's global ordinal must be long long");
static_assert(std::is_same<NO, Teko::NT>::value, "Teko's node must be Tpetra's default");

} // namespace

struct susp_tri_env {
  susp_ctx *ctx;
  RCP<const Teuchos::Comm<int>> comm;
  int live; // matrices and solvers created from it and not yet destroyed
};

struct susp_tri_matrix {
  susp_tri_env *env;
  RCP<const map_type> map;
  RCP<crs_type> A;
  long long row_begin;
  int nrows;
};

struct susp_tri_solver {
  susp_tri_matrix *A;
  susp_tri_solver_params p;
  std::vector<GO> block_gids[2]; // Teko: this rank's global rows of each block
  std::vector<int> f_is_p;       // Schur: [block_gids[0].size()] 1 for a pressure row of f
  RCP<op_type> prec;             // NULL: none
  double setup_seconds;
  std::vector<int> hist_iter; // history of the last solve
  std::vector<double> hist;
};

namespace {

// Raise a susp error from a caught exception (the message is Trilinos' own, first 400 chars:
// Teuchos messages are long and carry file/line of the throw).
int raise_exception(susp_ctx *ctx, int code, const char *func, const char *what) {
  std::string msg(what ? what : "unknown exception");
  if (msg.size() > 400) msg = msg.substr(0, 400) + " ...";
  return susp_error_raise(ctx, code, __FILE__, __LINE__, func, "Trilinos: %s", msg.c_str());
}

// Run f; turn any exception into a susp error code in ctx.
template <class F> int guarded(susp_ctx *ctx, const char *func, F &&f) {
  try {
    return f();
  } catch (const std::bad_alloc &e) {
    return raise_exception(ctx, SUSP_ERR_MEMORY, func, e.what());
  } catch (const std::exception &e) {
    return raise_exception(ctx, SUSP_ERR_SYSTEM, func, e.what());
  } catch (...) {
    return raise_exception(ctx, SUSP_ERR_SYSTEM, func, "non-standard exception");
  }
}

// Check the CSR rows of this rank and that the ranks tile [0, nglobal) in order. Collective:
// every rank learns whether any rank's rows were bad (so all return the same code).
int csr_check(susp_tri_env *env, const susp_tri_csr *c) {
  susp_ctx *ctx = env->ctx;
  MPI_Comm comm = susp_ctx_comm(ctx);
  char why[300] = "";
  if (!c || c->nrows < 0 || c->nglobal < 0 || c->row_begin < 0 ||
      c->row_begin + c->nrows > c->nglobal)
    snprintf(why, sizeof why, "rows [%lld, %lld) do not lie in [0, %lld)", c ? c->row_begin : -1,
             c ? c->row_begin + c->nrows : -1, c ? c->nglobal : -1);
  else if (c->nrows > 0 && (!c->rowptr || !c->col || !c->val))
    snprintf(why, sizeof why, "NULL rowptr, col or val with %d rows", c->nrows);
  else if (c->nrows > 0 && c->rowptr[0] != 0)
    snprintf(why, sizeof why, "rowptr[0] = %lld, not 0", c->rowptr[0]);
  for (int i = 0; !why[0] && i < c->nrows; i++) {
    if (c->rowptr[i + 1] < c->rowptr[i]) {
      snprintf(why, sizeof why, "rowptr decreases at local row %d (global %lld)", i,
               c->row_begin + i);
      break;
    }
    for (long long k = c->rowptr[i]; k < c->rowptr[i + 1]; k++) {
      if (c->col[k] < 0 || c->col[k] >= c->nglobal) {
        snprintf(why, sizeof why, "row %lld: column index %lld out of range [0, %lld)",
                 c->row_begin + i, c->col[k], c->nglobal);
        break;
      }
      if (!std::isfinite(c->val[k])) {
        snprintf(why, sizeof why, "row %lld, column %lld: value %g is not finite", c->row_begin + i,
                 c->col[k], c->val[k]);
        break;
      }
    }
  }
  // Tiling: the exclusive prefix sum of nrows must be row_begin; the total must be nglobal.
  long long mine[2] = {why[0] ? 1 : 0, c ? (long long)c->nrows : 0}, scan = 0, total[2] = {0, 0};
  SUSP_CALL_MPI(ctx, MPI_Exscan(&mine[1], &scan, 1, MPI_LONG_LONG, MPI_SUM, comm));
  if (susp_ctx_rank(ctx) == 0) scan = 0;
  if (!why[0] && scan != c->row_begin)
    snprintf(why, sizeof why, "row_begin = %lld but the ranks before own %lld rows", c->row_begin,
             scan);
  mine[0] = why[0] ? 1 : 0;
  SUSP_CALL_MPI(ctx, MPI_Allreduce(mine, total, 2, MPI_LONG_LONG, MPI_SUM, comm));
  if (!why[0] && total[1] != c->nglobal)
    snprintf(why, sizeof why, "the ranks own %lld rows in all, nglobal = %lld", total[1],
             c->nglobal);
  long long bad_local = why[0] ? 1 : 0, bad_any = 0;
  SUSP_CALL_MPI(ctx, MPI_Allreduce(&bad_local, &bad_any, 1, MPI_LONG_LONG, MPI_MAX, comm));
  if (why[0])
    return susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                            "CSR rows on rank %d: %s", susp_ctx_rank(ctx), why);
  SUSP_CHECK(ctx, !bad_any, SUSP_ERR_INPUT, "CSR rows are invalid on another rank");
  return SUSP_OK;
}

void fill_values(crs_type &A, const susp_tri_csr *c) {
  for (int i = 0; i < c->nrows; i++) {
    const long long k0 = c->rowptr[i], n = c->rowptr[i + 1] - k0;
    if (n == 0) continue;
    Teuchos::ArrayView<const GO> cols(c->col + k0, (Teuchos::Ordinal)n);
    Teuchos::ArrayView<const SC> vals(c->val + k0, (Teuchos::Ordinal)n);
    A.insertGlobalValues(c->row_begin + i, cols, vals);
  }
}

// ---- preconditioners ----------------------------------------------------------------------

const char *ifpack2_name(susp_tri_precond kind);

Teuchos::ParameterList ifpack2_params(const susp_tri_solver_params &p, susp_tri_precond kind) {
  Teuchos::ParameterList pl;
  switch (kind) {
  case SUSP_TRI_PREC_JACOBI:
  case SUSP_TRI_PREC_SGS:
    pl.set("relaxation: type", kind == SUSP_TRI_PREC_JACOBI ? "Jacobi" : "Symmetric Gauss-Seidel");
    pl.set("relaxation: sweeps", p.relax_sweeps);
    pl.set("relaxation: damping factor", p.relax_damping);
    break;
  case SUSP_TRI_PREC_CHEBYSHEV:
    pl.set("chebyshev: degree", p.chebyshev_degree);
    break;
  case SUSP_TRI_PREC_ILUT:
    pl.set("fact: ilut level-of-fill", p.ilut_fill);
    pl.set("fact: drop tolerance", p.ilut_drop);
    pl.set("fact: absolute threshold", p.ilu_athresh);
    pl.set("fact: relative threshold", p.ilu_rthresh);
    break;
  case SUSP_TRI_PREC_RILUK:
    pl.set("fact: iluk level-of-fill", p.riluk_level);
    pl.set("fact: absolute threshold", p.ilu_athresh);
    pl.set("fact: relative threshold", p.ilu_rthresh);
    break;
  case SUSP_TRI_PREC_SCHWARZ: {
    // Parameter names as Ifpack2_AdditiveSchwarz_def.hpp (13.2) reads them. The subdomain matrix
    // of a rank is A on its rows plus schwarz_overlap levels of neighbours in A's graph, cut off
    // there (zero Dirichlet-like data outside); on one rank there is no overlap and the inner ILU
    // sees the whole matrix. Reordering (Zoltan2) stays off: the same rows on 1 and 2 ranks.
    const susp_tri_precond inner =
        p.schwarz_inner == SUSP_TRI_SCHWARZ_RILUK ? SUSP_TRI_PREC_RILUK : SUSP_TRI_PREC_ILUT;
    pl.set("schwarz: overlap level", p.schwarz_overlap);
    pl.set("schwarz: combine mode", p.schwarz_combine == SUSP_TRI_SCHWARZ_ADD ? "ADD" : "ZERO");
    pl.set("schwarz: use reordering", false);
    if (p.schwarz_inner == SUSP_TRI_SCHWARZ_KLU2) {
      // Ifpack2::Details::Amesos2Wrapper (13.2) takes the solver name beside a sublist that must
      // be called "Amesos2" (Ifpack2_Details_Amesos2Wrapper_def.hpp, setParameters)
      Teuchos::ParameterList ip;
      ip.set("Amesos2 solver name", "KLU2");
      ip.sublist("Amesos2");
      pl.set("schwarz: inner preconditioner name", "AMESOS2");
      pl.set("schwarz: inner preconditioner parameters", ip);
    } else {
      pl.set("schwarz: inner preconditioner name", ifpack2_name(inner));
      pl.set("schwarz: inner preconditioner parameters", ifpack2_params(p, inner));
    }
    break;
  }
  default:
    break;
  }
  return pl;
}

const char *ifpack2_name(susp_tri_precond kind) {
  switch (kind) {
  case SUSP_TRI_PREC_JACOBI:
  case SUSP_TRI_PREC_SGS:
    return "RELAXATION";
  case SUSP_TRI_PREC_CHEBYSHEV:
    return "CHEBYSHEV";
  case SUSP_TRI_PREC_ILUT:
    return "ILUT";
  case SUSP_TRI_PREC_RILUK:
    return "RILUK";
  case SUSP_TRI_PREC_SCHWARZ:
    return "SCHWARZ";
  default:
    return "";
  }
}

RCP<op_type> build_ifpack2(const RCP<const crs_type> &A, const susp_tri_solver_params &p,
                           susp_tri_precond kind) {
  RCP<Ifpack2::Preconditioner<SC, LO, GO, NO>> M =
      Ifpack2::Factory::create<row_type>(ifpack2_name(kind), A);
  Teuchos::ParameterList pl = ifpack2_params(p, kind);
  M->setParameters(pl);
  M->initialize();
  M->compute();
  return M;
}

// MueLu smoothed aggregation. Amesos2's KLU2 (MueLu's default coarse solve) is wrong on more
// than one rank on Debian's 13.2 (DEPENDENCIES.md): there the coarse level gets symmetric
// Gauss-Seidel sweeps instead. Repartitioning is off (no Zoltan2 rebalancing needed at our
// sizes, and it would make 1 and 2 ranks take different paths).
// numeq: MueLu's "number of equations" (unknowns per node, consecutive rows; the node of a row
// is its global index / numeq, so the row map must start each rank at a multiple of numeq).
RCP<op_type> build_muelu(const RCP<crs_type> &A, const susp_tri_solver_params &p, int nranks,
                         int numeq = 1) {
  Teuchos::ParameterList pl;
  pl.set("verbosity", "none");
  pl.set("multigrid algorithm", p.muelu_algorithm == SUSP_TRI_MUELU_PG           ? "pg"
                                : p.muelu_algorithm == SUSP_TRI_MUELU_UNSMOOTHED ? "unsmoothed"
                                                                                 : "sa");
  pl.set("coarse: max size", p.muelu_coarse_max);
  pl.set("repartition: enable", false);
  // MueLu refuses pg unless told the matrix is nonsymmetric (MueLu_ParameterListInterpreter)
  if (p.muelu_algorithm == SUSP_TRI_MUELU_PG) pl.set("problem: symmetric", false);
  if (p.muelu_drop_tol > 0) pl.set("aggregation: drop tol", p.muelu_drop_tol);
  if (numeq > 1) pl.set("number of equations", numeq);
  Teuchos::ParameterList sm;
  if (p.muelu_smoother == SUSP_TRI_SMOOTH_CHEBYSHEV) {
    pl.set("smoother: type", "CHEBYSHEV");
    sm.set("chebyshev: degree", p.chebyshev_degree);
  } else {
    pl.set("smoother: type", "RELAXATION");
    sm.set("relaxation: type",
           p.muelu_smoother == SUSP_TRI_SMOOTH_JACOBI ? "Jacobi" : "Symmetric Gauss-Seidel");
    sm.set("relaxation: sweeps", p.relax_sweeps);
    sm.set("relaxation: damping factor",
           p.muelu_smoother == SUSP_TRI_SMOOTH_JACOBI ? 2.0 / 3.0 : p.relax_damping);
  }
  pl.set("smoother: params", sm);
  if (nranks > 1) {
    pl.set("coarse: type", "RELAXATION");
    Teuchos::ParameterList cp;
    cp.set("relaxation: type", "Symmetric Gauss-Seidel");
    cp.set("relaxation: sweeps", 4);
    pl.set("coarse: params", cp);
  }
  RCP<op_type> Aop = A;
  RCP<MueLu::TpetraOperator<SC, LO, GO, NO>> M = MueLu::CreateTpetraPreconditioner(Aop, pl);
  return M;
}

// A Teko inverse factory for one diagonal block: Ifpack2 ILUT / RILUK or MueLu SA on the
// block's Tpetra CrsMatrix (s M with a scalar s and no transpose, as Teko hands it over).
class BlockInverseFactory : public Teko::InverseFactory {
public:
  BlockInverseFactory(const susp_tri_solver_params &p, susp_tri_block_inverse kind, int nranks)
      : p_(p), kind_(kind), nranks_(nranks) {}

  Teko::InverseLinearOp buildInverse(const Teko::LinearOp &op) const override {
    SC scalar = 1.0;
    bool transp = false;
    RCP<const crs_type> M = Teko::TpetraHelpers::getTpetraCrsMatrix(op, &scalar, &transp);
    TEUCHOS_TEST_FOR_EXCEPTION(transp, std::runtime_error,
                               "susp Teko block inverse: transposed block");
    TEUCHOS_TEST_FOR_EXCEPTION(scalar == 0.0, std::runtime_error,
                               "susp Teko block inverse: zero-scaled block");
    RCP<op_type> inv;
    if (kind_ == SUSP_TRI_BLOCK_MUELU)
      inv = build_muelu(Teuchos::rcp_const_cast<crs_type>(M), p_, nranks_);
    else
      inv = build_ifpack2(M, p_,
                          kind_ == SUSP_TRI_BLOCK_RILUK ? SUSP_TRI_PREC_RILUK : SUSP_TRI_PREC_ILUT);
    RCP<Thyra::LinearOpBase<SC>> thy = Thyra::tpetraLinearOp<SC, LO, GO, NO>(
        Thyra::tpetraVectorSpace<SC, LO, GO, NO>(inv->getRangeMap()),
        Thyra::tpetraVectorSpace<SC, LO, GO, NO>(inv->getDomainMap()), inv);
    // (s M)^-1 = M^-1 / s
    if (scalar != 1.0)
      return Teuchos::rcp_const_cast<Thyra::LinearOpBase<SC>>(
          Thyra::scale<SC>(1.0 / scalar, thy).getConst());
    return thy;
  }
  void rebuildInverse(const Teko::LinearOp &source, Teko::InverseLinearOp &dest) const override {
    dest = buildInverse(source);
  }
  RCP<const Teuchos::ParameterList> getParameterList() const override {
    return Teuchos::null;
  }
  std::string toString() const override {
    return kind_ == SUSP_TRI_BLOCK_MUELU   ? "susp MueLu SA block inverse"
           : kind_ == SUSP_TRI_BLOCK_RILUK ? "susp Ifpack2 RILUK block inverse"
                                           : "susp Ifpack2 ILUT block inverse";
  }

private:
  susp_tri_solver_params p_;
  susp_tri_block_inverse kind_;
  int nranks_;
};

RCP<op_type> build_teko(susp_tri_solver *s) {
  const int nranks = s->A->env->comm->getSize();
  std::vector<std::vector<GO>> vars = {s->block_gids[0], s->block_gids[1]};
  RCP<Teko::TpetraHelpers::BlockedTpetraOperator> blocked =
      rcp(new Teko::TpetraHelpers::BlockedTpetraOperator(vars, s->A->A));
  RCP<Teko::InverseFactory> inv_u =
      rcp(new BlockInverseFactory(s->p, s->p.teko_velocity_inverse, nranks));
  RCP<Teko::InverseFactory> inv_p =
      rcp(new BlockInverseFactory(s->p, s->p.teko_pressure_inverse, nranks));
  RCP<Teko::PreconditionerFactory> factory;
  if (s->p.teko_type == SUSP_TRI_TEKO_SIMPLE) {
    factory = rcp(new Teko::NS::SIMPLEPreconditionerFactory(inv_u, inv_p, s->p.teko_simple_alpha));
  } else {
    std::vector<RCP<Teko::InverseFactory>> invs = {inv_u, inv_p};
    RCP<const Teko::BlockInvDiagonalStrategy> diag = rcp(new Teko::InvFactoryDiagStrategy(invs));
    if (s->p.teko_type == SUSP_TRI_TEKO_JACOBI)
      factory = rcp(new Teko::JacobiPreconditionerFactory(diag));
    else
      factory = rcp(new Teko::GaussSeidelPreconditionerFactory(Teko::GS_UseLowerTriangle, diag));
  }
  RCP<Teko::TpetraHelpers::TpetraBlockPreconditioner> M =
      rcp(new Teko::TpetraHelpers::TpetraBlockPreconditioner(factory));
  M->buildPreconditioner(blocked);
  return M;
}

// The common part of our block preconditioners: square on one map (A's row map), no transpose.
class SquareOperator : public op_type {
public:
  explicit SquareOperator(const RCP<const map_type> &map) : map_(map) {}
  RCP<const map_type> getDomainMap() const override {
    return map_;
  }
  RCP<const map_type> getRangeMap() const override {
    return map_;
  }
  bool hasTransposeApply() const override {
    return false;
  }

protected:
  RCP<const map_type> map_;
};

// ---- 2 x 2 field blocks of A (M_A of SUSP_TRI_PREC_SCHUR with SUSP_TRI_SCHUR_BLOCK) --------
//
// A (the f rows and columns of the Schur split: every velocity and pressure unknown but the
// pinned pressure of point 0) split by field, A = [A_uu A_up; A_pu A_pp]. In the staggered GMLS
// system (METHOD.md section 2) the momentum rows are a vector Laplacian minus the pressure
// gradient (A_uu, A_up), the pressure rows a Poisson operator (A_pp) whose only velocity terms
// are those of the Neumann rows on the walls and bodies (A_pu); so the block upper-triangular
// P = [A_uu A_up; 0 A_pp] drops only the boundary coupling A_pu:
//   upper:    y_p = M_pp r_p,  y_u = M_uu (r_u - A_up y_p)
//   lower:    y_u = M_uu r_u,  y_p = M_pp (r_p - A_pu y_u)
//   diagonal: y_u = M_uu r_u,  y_p = M_pp r_p
// with M_uu ~ A_uu^-1, M_pp ~ A_pp^-1 MueLu (multilevel), Ifpack2 ILUT / RILU(k) or KLU2 (exact
// per rank, a reference). The lower order drops A_up instead; in either order, with exact
// blocks, all but rank(A_pu) <= (Neumann rows) eigenvalues of the preconditioned operator are 1
// (lower: K P^-1 = [I + X, A_up A_pp^-1; 0, I], X = -A_up A_pp^-1 A_pu A_uu^-1): measured with
// exact blocks, 30 / 31 / 34 GMRES iterations (lower) and 36 / 38 / 40 (upper) at N = 8 / 12 /
// 16 (docs/gmls_solvers.md, "Multilevel"), so the default is lower. Each block
// gets its own contiguous numbering (rank r owns a range, rows in A's local order), so MueLu's
// "number of equations" = 3 groups a point's three velocity rows into one node.
class FieldBlockOperator : public SquareOperator {
public:
  FieldBlockOperator(const RCP<const crs_type> &A, const std::vector<int> &is_p,
                     const susp_tri_solver_params &p, int nranks)
      : SquareOperator(A->getRowMap()), order_(p.schur_block) {
    const RCP<const Teuchos::Comm<int>> comm = map_->getComm();
    const Tpetra::global_size_t inv = Teuchos::OrdinalTraits<Tpetra::global_size_t>::invalid();
    const size_t n = is_p.size(); // A's local rows, in its row map's order
    std::vector<LO> pos(n);       // [n] the row's local index within its field
    for (size_t j = 0; j < n; j++) {
      std::vector<LO> &lids = is_p[j] ? p_lid_ : u_lid_;
      pos[j] = (LO)lids.size();
      lids.push_back((LO)j);
    }
    mapu_ = rcp(new map_type(inv, u_lid_.size(), (GO)0, comm));
    mapp_ = rcp(new map_type(inv, p_lid_.size(), (GO)0, comm));
    // [n] x 2: field (0 u, 1 p) and the row's number in its field's map, imported onto A's
    // column map so that off-rank columns are classified and renumbered too
    const RCP<const map_type> colmap = A->getColMap();
    mv_type tag(map_, 2), ctag(colmap, 2);
    {
      auto h = tag.getLocalViewHost(Tpetra::Access::OverwriteAll);
      for (size_t j = 0; j < n; j++) {
        h(j, 0) = is_p[j] ? 1.0 : 0.0;
        h(j, 1) = (double)(is_p[j] ? mapp_ : mapu_)->getGlobalElement(pos[j]);
      }
    }
    Tpetra::Import<LO, GO, NO> imp(map_, colmap);
    ctag.doImport(tag, imp, Tpetra::INSERT);
    // rows of block [row field][column field]: new global columns and values
    std::vector<std::vector<GO>> cols[2][2];
    std::vector<std::vector<SC>> vals[2][2];
    for (int a = 0; a < 2; a++)
      for (int b = 0; b < 2; b++) {
        cols[a][b].resize(a ? p_lid_.size() : u_lid_.size());
        vals[a][b].resize(a ? p_lid_.size() : u_lid_.size());
      }
    {
      auto hc = ctag.getLocalViewHost(Tpetra::Access::ReadOnly);
      for (size_t j = 0; j < n; j++) {
        typename crs_type::local_inds_host_view_type ind;
        typename crs_type::values_host_view_type val;
        A->getLocalRowView((LO)j, ind, val);
        const int a = is_p[j] ? 1 : 0;
        for (size_t k = 0; k < ind.extent(0); k++) {
          const int b = hc(ind(k), 0) > 0.5 ? 1 : 0;
          cols[a][b][pos[j]].push_back((GO)std::llround(hc(ind(k), 1)));
          vals[a][b][pos[j]].push_back(val(k));
        }
      }
    }
    const RCP<const map_type> maps[2] = {mapu_, mapp_};
    RCP<crs_type> blk[2][2];
    for (int a = 0; a < 2; a++)
      for (int b = 0; b < 2; b++) {
        std::vector<size_t> cnt(cols[a][b].size());
        for (size_t j = 0; j < cnt.size(); j++)
          cnt[j] = std::max<size_t>(cols[a][b][j].size(), 1);
        blk[a][b] = rcp(new crs_type(maps[a], Teuchos::ArrayView<const size_t>(cnt)));
        for (size_t j = 0; j < cnt.size(); j++)
          if (!cols[a][b][j].empty())
            blk[a][b]->insertGlobalValues(maps[a]->getGlobalElement((LO)j),
                                          Teuchos::ArrayView<const GO>(cols[a][b][j]),
                                          Teuchos::ArrayView<const SC>(vals[a][b][j]));
        blk[a][b]->fillComplete(maps[b], maps[a]);
      }
    Aup_ = blk[0][1];
    Apu_ = blk[1][0];
    // MueLu with three velocity rows per point: every rank's count a multiple of 3, else its
    // nodes would straddle points (the other inverses do not group rows)
    const int veq = p.schur_velocity == SUSP_TRI_BLOCK_MUELU ? p.schur_velocity_equations : 1;
    int bad = (int)(u_lid_.size() % (size_t)veq != 0), any = 0;
    Teuchos::reduceAll<int, int>(*comm, Teuchos::REDUCE_MAX, bad, Teuchos::outArg(any));
    TEUCHOS_TEST_FOR_EXCEPTION(any, std::runtime_error,
                               "susp Schur block preconditioner: a rank's velocity rows are not "
                               "a multiple of schur_velocity_equations = "
                                   << veq);
    Muu_ = block_inverse(blk[0][0], p.schur_velocity, p, nranks, veq);
    Mpp_ = block_inverse(blk[1][1], p.schur_pressure, p, nranks, 1);
  }

  // Y = alpha P^-1 X + beta Y
  void apply(const mv_type &X, mv_type &Y, Teuchos::ETransp mode = Teuchos::NO_TRANS,
             SC alpha = Teuchos::ScalarTraits<SC>::one(),
             SC beta = Teuchos::ScalarTraits<SC>::zero()) const override {
    TEUCHOS_TEST_FOR_EXCEPTION(mode != Teuchos::NO_TRANS, std::logic_error,
                               "susp Schur block preconditioner: no transpose apply");
    const size_t nv = X.getNumVectors();
    mv_type ru(mapu_, nv), rp(mapp_, nv), yu(mapu_, nv), yp(mapp_, nv), out(map_, nv);
    {
      auto hx = X.getLocalViewHost(Tpetra::Access::ReadOnly);
      auto hu = ru.getLocalViewHost(Tpetra::Access::OverwriteAll);
      auto hp = rp.getLocalViewHost(Tpetra::Access::OverwriteAll);
      for (size_t k = 0; k < nv; k++) {
        for (size_t j = 0; j < u_lid_.size(); j++)
          hu(j, k) = hx(u_lid_[j], k);
        for (size_t j = 0; j < p_lid_.size(); j++)
          hp(j, k) = hx(p_lid_[j], k);
      }
    }
    if (order_ == SUSP_TRI_SCHUR_UPPER) {
      Mpp_->apply(rp, yp);
      Aup_->apply(yp, ru, Teuchos::NO_TRANS, -1.0, 1.0); // r_u - A_up y_p
      Muu_->apply(ru, yu);
    } else if (order_ == SUSP_TRI_SCHUR_LOWER) {
      Muu_->apply(ru, yu);
      Apu_->apply(yu, rp, Teuchos::NO_TRANS, -1.0, 1.0); // r_p - A_pu y_u
      Mpp_->apply(rp, yp);
    } else {
      Muu_->apply(ru, yu);
      Mpp_->apply(rp, yp);
    }
    {
      auto hu = yu.getLocalViewHost(Tpetra::Access::ReadOnly);
      auto hp = yp.getLocalViewHost(Tpetra::Access::ReadOnly);
      auto ho = out.getLocalViewHost(Tpetra::Access::OverwriteAll);
      for (size_t k = 0; k < nv; k++) {
        for (size_t j = 0; j < u_lid_.size(); j++)
          ho(u_lid_[j], k) = hu(j, k);
        for (size_t j = 0; j < p_lid_.size(); j++)
          ho(p_lid_[j], k) = hp(j, k);
      }
    }
    Y.update(alpha, out, beta);
  }

private:
  static RCP<op_type> block_inverse(const RCP<crs_type> &M, susp_tri_block_inverse kind,
                                    const susp_tri_solver_params &p, int nranks, int numeq) {
    if (kind == SUSP_TRI_BLOCK_MUELU) return build_muelu(M, p, nranks, numeq);
    if (kind == SUSP_TRI_BLOCK_KLU2) {
      // Ifpack2's Amesos2 wrapper: the parameter sublist must be called "Amesos2" (as Schwarz)
      RCP<Ifpack2::Preconditioner<SC, LO, GO, NO>> K =
          Ifpack2::Factory::create<row_type>("AMESOS2", RCP<const row_type>(M));
      Teuchos::ParameterList pl;
      pl.set("Amesos2 solver name", "KLU2");
      pl.sublist("Amesos2");
      K->setParameters(pl);
      K->initialize();
      K->compute();
      return K;
    }
    return build_ifpack2(M, p,
                         kind == SUSP_TRI_BLOCK_RILUK ? SUSP_TRI_PREC_RILUK : SUSP_TRI_PREC_ILUT);
  }

  RCP<const map_type> mapu_, mapp_;
  susp_tri_schur_block order_;
  std::vector<LO> u_lid_, p_lid_; // A's local rows of each field, in order
  RCP<crs_type> Aup_, Apu_;       // u rows x p columns, p rows x u columns
  RCP<op_type> Muu_, Mpp_;        // ~ A_uu^-1, ~ A_pp^-1
};

// ---- Schur complement on the global unknowns (SUSP_TRI_PREC_SCHUR) ------------------------
//
// K = [A B; C G] with f = the unknowns marked 0 in the block partition (many, local: the
// velocity-pressure rows of a GMLS Stokes system) and g = those marked 1 (few, global: body
// V, Omega, the pressure-constant multiplier). With M_A ~ A^-1 (Ifpack2 on A alone, whose graph
// no longer contains the dense multiplier row and column), W = M_A B (one M_A application per
// g column, at set-up) and S = G - C W (ng x ng, dense, the same on every rank, LAPACK LU), the
// preconditioner is the exact inverse of [M_A^-1 B; C G]:
//   y = M_A r_f,  z = S^-1 (r_g - C y),  x_f = y - W z,  x_g = z
// (x_f = M_A (r_f - B z) = y - M_A B z: one M_A application per apply). Why: block-Jacobi ILU
// across ranks and overlapping Schwarz put the zero-diagonal body and multiplier rows in the
// middle of each rank's factorisation (docs/gmls_solvers.md, "Overlapping Schwarz"); here they
// are never factored incompletely, and on one and on two ranks S couples them exactly.
class SchurOperator : public SquareOperator {
public:
  SchurOperator(const RCP<const crs_type> &K, const std::vector<GO> &f_gids,
                const std::vector<GO> &g_gids, const std::vector<int> &f_is_p,
                const susp_tri_solver_params &p, MPI_Comm comm)
      : SquareOperator(K->getRowMap()), comm_(comm) {
    const RCP<const Teuchos::Comm<int>> tcomm = map_->getComm();
    const Tpetra::global_size_t inv = Teuchos::OrdinalTraits<Tpetra::global_size_t>::invalid();
    // every rank's g unknowns, in rank order: the rows and columns of the dense S
    int nmine = (int)g_gids.size(), size = tcomm->getSize();
    std::vector<int> cnt((size_t)size), dsp((size_t)size + 1, 0);
    mpi_ok(MPI_Allgather(&nmine, 1, MPI_INT, cnt.data(), 1, MPI_INT, comm_));
    for (int q = 0; q < size; q++)
      dsp[q + 1] = dsp[q] + cnt[q];
    ng_ = dsp[size];
    g_all_.resize((size_t)ng_);
    mpi_ok(MPI_Allgatherv(g_gids.data(), nmine, MPI_LONG_LONG, g_all_.data(), cnt.data(),
                          dsp.data(), MPI_LONG_LONG, comm_));
    for (int c = 0; c < ng_; c++)
      gpos_[g_all_[c]] = c;
    const int me = tcomm->getRank();
    for (size_t j = 0; j < f_gids.size(); j++)
      f_lid_.push_back(map_->getLocalElement(f_gids[j]));
    for (size_t j = 0; j < g_gids.size(); j++) {
      g_lid_.push_back(map_->getLocalElement(g_gids[j]));
      g_pos_.push_back(dsp[me] + (int)j);
    }
    mapf_ = rcp(new map_type(inv, Teuchos::ArrayView<const GO>(f_gids.data(), f_gids.size()), (GO)0,
                             tcomm));
    mapg_ = rcp(new map_type(inv, Teuchos::ArrayView<const GO>(g_gids.data(), g_gids.size()), (GO)0,
                             tcomm));
    // Split this rank's rows of K into A (f rows, f columns), B (f rows, g columns: a
    // MultiVector with ng columns), C (g rows, f columns) and G (dense, this rank's g rows).
    const RCP<const map_type> colmap = K->getColMap();
    std::vector<double> G((size_t)ng_ * ng_, 0.0); // column-major ng x ng
    RCP<mv_type> B = rcp(new mv_type(mapf_, (size_t)ng_));
    std::vector<size_t> cnt_f(f_lid_.size()), cnt_g(g_lid_.size());
    std::vector<std::vector<GO>> colsf(f_lid_.size()), colsg(g_lid_.size());
    std::vector<std::vector<SC>> valsf(f_lid_.size()), valsg(g_lid_.size());
    {
      auto hb = B->getLocalViewHost(Tpetra::Access::ReadWrite);
      for (int pass = 0; pass < 2; pass++) {
        const std::vector<LO> &lids = pass ? g_lid_ : f_lid_;
        for (size_t j = 0; j < lids.size(); j++) {
          typename crs_type::local_inds_host_view_type ind;
          typename crs_type::values_host_view_type val;
          K->getLocalRowView(lids[j], ind, val);
          for (size_t k = 0; k < ind.extent(0); k++) {
            const GO col = colmap->getGlobalElement(ind(k));
            auto it = gpos_.find(col);
            if (it == gpos_.end()) {
              (pass ? colsg : colsf)[j].push_back(col);
              (pass ? valsg : valsf)[j].push_back(val(k));
            } else if (pass) {
              G[(size_t)g_pos_[j] + (size_t)ng_ * it->second] += val(k);
            } else {
              hb(j, it->second) += val(k);
            }
          }
        }
      }
    }
    for (size_t j = 0; j < f_lid_.size(); j++)
      cnt_f[j] = std::max<size_t>(colsf[j].size(), 1);
    for (size_t j = 0; j < g_lid_.size(); j++)
      cnt_g[j] = std::max<size_t>(colsg[j].size(), 1);
    RCP<crs_type> A = rcp(new crs_type(mapf_, Teuchos::ArrayView<const size_t>(cnt_f)));
    for (size_t j = 0; j < f_lid_.size(); j++)
      if (!colsf[j].empty())
        A->insertGlobalValues(f_gids[j], Teuchos::ArrayView<const GO>(colsf[j]),
                              Teuchos::ArrayView<const SC>(valsf[j]));
    A->fillComplete(mapf_, mapf_);
    C_ = rcp(new crs_type(mapg_, Teuchos::ArrayView<const size_t>(cnt_g)));
    for (size_t j = 0; j < g_lid_.size(); j++)
      if (!colsg[j].empty())
        C_->insertGlobalValues(g_gids[j], Teuchos::ArrayView<const GO>(colsg[j]),
                               Teuchos::ArrayView<const SC>(valsg[j]));
    C_->fillComplete(mapf_, mapg_);
    nnz_A_ = (long long)A->getGlobalNumEntries();
    const susp_tri_precond inner = p.schur_inner == SUSP_TRI_SCHUR_RILUK     ? SUSP_TRI_PREC_RILUK
                                   : p.schur_inner == SUSP_TRI_SCHUR_SCHWARZ ? SUSP_TRI_PREC_SCHWARZ
                                                                             : SUSP_TRI_PREC_ILUT;
    if (p.schur_inner == SUSP_TRI_SCHUR_BLOCK)
      MA_ = rcp(new FieldBlockOperator(A, f_is_p, p, tcomm->getSize()));
    else
      MA_ = build_ifpack2(A, p, inner);
    // W = M_A B, S = G - C W
    W_ = rcp(new mv_type(mapf_, (size_t)ng_));
    MA_->apply(*B, *W_);
    mv_type CW(mapg_, (size_t)ng_);
    C_->apply(*W_, CW);
    std::vector<double> cw = to_dense(CW);
    S_.resize((size_t)ng_ * ng_);
    for (size_t k = 0; k < S_.size(); k++)
      S_[k] = G[k] - cw[k];
    mpi_ok(MPI_Allreduce(MPI_IN_PLACE, S_.data(), (int)S_.size(), MPI_DOUBLE, MPI_SUM, comm_));
    for (size_t k = 0; k < S_.size(); k++)
      TEUCHOS_TEST_FOR_EXCEPTION(!std::isfinite(S_[k]), std::runtime_error,
                                 "susp Schur preconditioner: S = G - C M_A B is not finite "
                                 "(M_A failed on A)");
    piv_.resize((size_t)ng_);
    int info = 0;
    Teuchos::LAPACK<int, SC> lapack;
    lapack.GETRF(ng_, ng_, S_.data(), ng_, piv_.data(), &info);
    TEUCHOS_TEST_FOR_EXCEPTION(info != 0, std::runtime_error,
                               "susp Schur preconditioner: the " << ng_ << " x " << ng_
                                                                 << " Schur complement is "
                                                                    "singular (LAPACK dgetrf "
                                                                    "info "
                                                                 << info << ")");
  }

  // Y = alpha P^-1 X + beta Y
  void apply(const mv_type &X, mv_type &Y, Teuchos::ETransp mode = Teuchos::NO_TRANS,
             SC alpha = Teuchos::ScalarTraits<SC>::one(),
             SC beta = Teuchos::ScalarTraits<SC>::zero()) const override {
    TEUCHOS_TEST_FOR_EXCEPTION(mode != Teuchos::NO_TRANS, std::logic_error,
                               "susp Schur preconditioner: no transpose apply");
    const size_t nv = X.getNumVectors();
    mv_type rf(mapf_, nv), yf(mapf_, nv), t(mapg_, nv), out(map_, nv);
    std::vector<double> z((size_t)ng_ * nv, 0.0); // column-major ng x nv
    {
      auto hx = X.getLocalViewHost(Tpetra::Access::ReadOnly);
      auto hr = rf.getLocalViewHost(Tpetra::Access::OverwriteAll);
      for (size_t k = 0; k < nv; k++) {
        for (size_t j = 0; j < f_lid_.size(); j++)
          hr(j, k) = hx(f_lid_[j], k);
        for (size_t j = 0; j < g_lid_.size(); j++)
          z[(size_t)g_pos_[j] + ng_ * k] = hx(g_lid_[j], k);
      }
    }
    MA_->apply(rf, yf); // y = M_A r_f
    C_->apply(yf, t);   // C y on the g rows
    {
      auto ht = t.getLocalViewHost(Tpetra::Access::ReadOnly);
      for (size_t k = 0; k < nv; k++)
        for (size_t j = 0; j < g_lid_.size(); j++)
          z[(size_t)g_pos_[j] + ng_ * k] -= ht(j, k);
    }
    mpi_ok(MPI_Allreduce(MPI_IN_PLACE, z.data(), (int)z.size(), MPI_DOUBLE, MPI_SUM, comm_));
    int info = 0;
    Teuchos::LAPACK<int, SC> lapack;
    lapack.GETRS('N', ng_, (int)nv, S_.data(), ng_, piv_.data(), z.data(), ng_, &info);
    TEUCHOS_TEST_FOR_EXCEPTION(info != 0, std::runtime_error,
                               "susp Schur preconditioner: dgetrs info " << info);
    {
      auto hy = yf.getLocalViewHost(Tpetra::Access::ReadOnly);
      auto hw = W_->getLocalViewHost(Tpetra::Access::ReadOnly);
      auto ho = out.getLocalViewHost(Tpetra::Access::OverwriteAll);
      for (size_t k = 0; k < nv; k++) {
        for (size_t j = 0; j < f_lid_.size(); j++) {
          double v = hy(j, k);
          for (int c = 0; c < ng_; c++)
            v -= hw(j, c) * z[(size_t)c + ng_ * k];
          ho(f_lid_[j], k) = v;
        }
        for (size_t j = 0; j < g_lid_.size(); j++)
          ho(g_lid_[j], k) = z[(size_t)g_pos_[j] + ng_ * k];
      }
    }
    Y.update(alpha, out, beta);
  }

  int nglobal_unknowns() const {
    return ng_;
  }
  long long nnz_A() const {
    return nnz_A_;
  }

private:
  static void mpi_ok(int rc) {
    TEUCHOS_TEST_FOR_EXCEPTION(rc != MPI_SUCCESS, std::runtime_error,
                               "susp Schur preconditioner: MPI error " << rc);
  }
  // A MultiVector on mapg_ with ng columns -> the dense ng x ng (column-major) rows of this
  // rank, zero elsewhere (summed over the ranks by the caller).
  std::vector<double> to_dense(const mv_type &V) const {
    std::vector<double> d((size_t)ng_ * ng_, 0.0);
    auto h = V.getLocalViewHost(Tpetra::Access::ReadOnly);
    for (int c = 0; c < ng_; c++)
      for (size_t j = 0; j < g_lid_.size(); j++)
        d[(size_t)g_pos_[j] + (size_t)ng_ * c] = h(j, c);
    return d;
  }

  RCP<const map_type> mapf_, mapg_;
  MPI_Comm comm_;
  int ng_ = 0;
  std::vector<GO> g_all_;            // [ng] the g unknowns of all ranks, rank order
  std::unordered_map<GO, int> gpos_; // g unknown -> its position in g_all_
  std::vector<LO> f_lid_, g_lid_;    // this rank's f and g rows (local ids in K's map)
  std::vector<int> g_pos_;           // [g_lid_.size()] position in g_all_
  RCP<crs_type> C_;                  // g rows x f columns
  RCP<op_type> MA_;                  // ~ A^-1
  RCP<mv_type> W_;                   // M_A B, [nf_local] x ng
  std::vector<double> S_;            // LU factors of S, ng x ng column-major
  std::vector<int> piv_;             // [ng]
  long long nnz_A_ = 0;
};

RCP<op_type> build_schur(susp_tri_solver *s) {
  return rcp(new SchurOperator(s->A->A, s->block_gids[0], s->block_gids[1], s->f_is_p, s->p,
                               susp_ctx_comm(s->A->env->ctx)));
}

int build_precond(susp_tri_solver *s) {
  const susp_tri_precond kind = s->p.precond;
  const double t0 = MPI_Wtime();
  switch (kind) {
  case SUSP_TRI_PREC_NONE:
    s->prec = Teuchos::null;
    break;
  case SUSP_TRI_PREC_JACOBI:
  case SUSP_TRI_PREC_SGS:
  case SUSP_TRI_PREC_CHEBYSHEV:
  case SUSP_TRI_PREC_ILUT:
  case SUSP_TRI_PREC_RILUK:
  case SUSP_TRI_PREC_SCHWARZ:
    s->prec = build_ifpack2(s->A->A, s->p, kind);
    break;
  case SUSP_TRI_PREC_MUELU:
    s->prec = build_muelu(s->A->A, s->p, s->A->env->comm->getSize());
    break;
  case SUSP_TRI_PREC_TEKO:
    s->prec = build_teko(s);
    break;
  case SUSP_TRI_PREC_SCHUR:
    s->prec = build_schur(s);
    break;
  }
  s->setup_seconds = MPI_Wtime() - t0;
  return SUSP_OK;
}

// Belos' "Brief" status output, one line per check: "Iter  12, [ 1] :    1.234567e-05" (one
// "[k] :" per right-hand side, continuation lines without "Iter"). Parsed into the history:
// iteration number and the largest residual over the right-hand sides.
void parse_history(const std::string &text, std::vector<int> &iters, std::vector<double> &res) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    size_t bracket = line.find("] :");
    if (bracket == std::string::npos) continue;
    size_t it = line.find("Iter ");
    const char *num = line.c_str() + bracket + 3;
    char *end = nullptr;
    double v = std::strtod(num, &end);
    if (end == num) continue; // "---": the test was not evaluated
    if (it != std::string::npos) {
      int k = std::atoi(line.c_str() + it + 5);
      if (!iters.empty() && iters.back() == k) {
        res.back() = v; // the final check is printed twice
      } else {
        iters.push_back(k);
        res.push_back(v);
      }
    } else if (!res.empty()) {
      res.back() = std::max(res.back(), v);
    }
  }
}

// Share the history parsed on the rank that has it (Belos prints on MPI_COMM_WORLD rank 0
// only) with every rank of the run's communicator.
int share_history(susp_tri_solver *s) {
  susp_ctx *ctx = s->A->env->ctx;
  MPI_Comm comm = susp_ctx_comm(ctx);
  struct {
    int n, rank;
  } mine = {(int)s->hist.size(), susp_ctx_rank(ctx)}, best = {0, 0};
  SUSP_CALL_MPI(ctx, MPI_Allreduce(&mine, &best, 1, MPI_2INT, MPI_MAXLOC, comm));
  s->hist.resize((size_t)best.n);
  s->hist_iter.resize((size_t)best.n);
  if (best.n > 0) {
    SUSP_CALL_MPI(ctx, MPI_Bcast(s->hist.data(), best.n, MPI_DOUBLE, best.rank, comm));
    SUSP_CALL_MPI(ctx, MPI_Bcast(s->hist_iter.data(), best.n, MPI_INT, best.rank, comm));
  }
  return SUSP_OK;
}

// Copy [nvec][nrows] C data into a Tpetra MultiVector and back (column k = vector k).
void mv_from_c(mv_type &X, const double *x, int nrows) {
  auto h = X.getLocalViewHost(Tpetra::Access::OverwriteAll);
  for (size_t k = 0; k < X.getNumVectors(); k++)
    for (int i = 0; i < nrows; i++)
      h(i, k) = x[k * (size_t)nrows + i];
}
void mv_to_c(const mv_type &X, double *x, int nrows) {
  auto h = X.getLocalViewHost(Tpetra::Access::ReadOnly);
  for (size_t k = 0; k < X.getNumVectors(); k++)
    for (int i = 0; i < nrows; i++)
      x[k * (size_t)nrows + i] = h(i, k);
}

} // namespace

// ---- C API --------------------------------------------------------------------------------

extern "C" {

const char *susp_tri_krylov_name(susp_tri_krylov k) {
  switch (k) {
  case SUSP_TRI_GMRES:
    return "gmres";
  case SUSP_TRI_BLOCK_GMRES:
    return "block_gmres";
  case SUSP_TRI_CG:
    return "cg";
  }
  return "?";
}

const char *susp_tri_precond_name(susp_tri_precond p) {
  static const char *const names[] = {"none",  "jacobi", "sgs",  "chebyshev", "ilut",
                                      "riluk", "muelu",  "teko", "schwarz",   "schur"};
  return (int)p >= 0 && (int)p < 10 ? names[p] : "?";
}

int susp_tri_precond_is_symmetric(susp_tri_precond p) {
  return p == SUSP_TRI_PREC_NONE || p == SUSP_TRI_PREC_JACOBI || p == SUSP_TRI_PREC_SGS ||
         p == SUSP_TRI_PREC_CHEBYSHEV || p == SUSP_TRI_PREC_MUELU;
}

namespace {

// Kokkos (under Tpetra) cannot be initialised again once finalised, so an environment never
// finalises Tpetra itself: the first one to initialise it registers this callback as the delete
// function of an attribute on MPI_COMM_SELF, which MPI_Finalize calls first, while MPI is still
// usable (MPI standard, section "Allowing User Functions at Process Termination"). A second
// backend in one process (susp compare with two GMLS runs, a test that creates several) then
// finds Tpetra initialised and reuses it.
int finalize_tpetra_at_mpi_finalize(MPI_Comm, int, void *, void *) {
  try {
    if (Tpetra::isInitialized()) Tpetra::finalize();
  } catch (...) {
    // nothing to report to: no context is alive at MPI_Finalize
  }
  return MPI_SUCCESS;
}

void initialize_tpetra_once() {
  if (Tpetra::isInitialized()) return;
  int argc = 0;
  char **argv = nullptr;
  // The default communicator Tpetra keeps is MPI_COMM_WORLD, which outlives every context; the
  // bridge itself always uses the environment's own communicator.
  Tpetra::initialize(&argc, &argv);
  int key = MPI_KEYVAL_INVALID;
  if (MPI_Comm_create_keyval(MPI_COMM_NULL_COPY_FN, finalize_tpetra_at_mpi_finalize, &key,
                             nullptr) != MPI_SUCCESS ||
      MPI_Comm_set_attr(MPI_COMM_SELF, key, nullptr) != MPI_SUCCESS)
    throw std::runtime_error("cannot register Tpetra::finalize with MPI_Finalize");
}

} // namespace

int susp_tri_env_create(susp_ctx *ctx, susp_tri_env **env) {
  *env = nullptr;
  int mpi_on = 0;
  MPI_Initialized(&mpi_on);
  SUSP_CHECK(ctx, mpi_on, SUSP_ERR_INTERNAL, "susp_tri_env_create called before MPI_Init");
  return guarded(ctx, __func__, [&]() -> int {
    std::unique_ptr<susp_tri_env> e(new susp_tri_env());
    e->ctx = ctx;
    // The context's own (duplicated) communicator; Teuchos does not free it.
    e->comm = rcp(new Teuchos::MpiComm<int>(Teuchos::opaqueWrapper(susp_ctx_comm(ctx))));
    initialize_tpetra_once();
    *env = e.release();
    return SUSP_OK;
  });
}

void susp_tri_env_destroy(susp_tri_env **env) {
  if (!env || !*env) return;
  susp_tri_env *e = *env;
  if (e->live > 0) // a programming error: the live objects' views outlive their environment
    susp_log_warn(e->ctx, "trilinos: environment destroyed with %d live objects", e->live);
  e->comm = Teuchos::null;
  delete e;
  *env = nullptr;
}

int susp_tri_matrix_create(susp_tri_env *env, const susp_tri_csr *csr, susp_tri_matrix **A) {
  *A = nullptr;
  susp_ctx *ctx = env->ctx;
  SUSP_CALL(ctx, csr_check(env, csr));
  return guarded(ctx, __func__, [&]() -> int {
    std::unique_ptr<susp_tri_matrix> m(new susp_tri_matrix());
    m->env = env;
    m->row_begin = csr->row_begin;
    m->nrows = csr->nrows;
    // Contiguous map with this rank's count: rows row_begin.. (checked to tile in rank order).
    m->map = rcp(
        new map_type((Tpetra::global_size_t)csr->nglobal, (size_t)csr->nrows, (GO)0, env->comm));
    SUSP_CHECK(ctx, csr->nrows == 0 || m->map->getMinGlobalIndex() == csr->row_begin,
               SUSP_ERR_INTERNAL, "Tpetra map starts at %lld, rows at %lld",
               (long long)m->map->getMinGlobalIndex(), csr->row_begin);
    std::vector<size_t> count((size_t)csr->nrows);
    for (int i = 0; i < csr->nrows; i++)
      count[i] = (size_t)(csr->rowptr[i + 1] - csr->rowptr[i]);
    m->A = rcp(new crs_type(m->map, Teuchos::ArrayView<const size_t>(count.data(), count.size())));
    fill_values(*m->A, csr);
    m->A->fillComplete(m->map, m->map);
    env->live++;
    *A = m.release();
    return SUSP_OK;
  });
}

int susp_tri_matrix_update(susp_tri_matrix *A, const susp_tri_csr *csr) {
  susp_ctx *ctx = A->env->ctx;
  SUSP_CALL(ctx, csr_check(A->env, csr));
  SUSP_CHECK(ctx, csr->row_begin == A->row_begin && csr->nrows == A->nrows, SUSP_ERR_INPUT,
             "matrix update: rows [%lld, +%d) differ from the matrix's [%lld, +%d)", csr->row_begin,
             csr->nrows, A->row_begin, A->nrows);
  return guarded(ctx, __func__, [&]() -> int {
    A->A->resumeFill();
    A->A->setAllToScalar(0.0);
    int bad_row = -1;
    for (int i = 0; i < csr->nrows && bad_row < 0; i++) {
      const long long k0 = csr->rowptr[i], n = csr->rowptr[i + 1] - k0;
      if (n == 0) continue;
      Teuchos::ArrayView<const GO> cols(csr->col + k0, (Teuchos::Ordinal)n);
      Teuchos::ArrayView<const SC> vals(csr->val + k0, (Teuchos::Ordinal)n);
      // sumInto: duplicates add up as in create; the count is of entries found.
      if (A->A->sumIntoGlobalValues(csr->row_begin + i, cols, vals) != (LO)n) bad_row = i;
    }
    A->A->fillComplete(A->map, A->map);
    int bad_any = 0, mine = bad_row >= 0;
    SUSP_CALL_MPI(ctx, MPI_Allreduce(&mine, &bad_any, 1, MPI_INT, MPI_MAX, susp_ctx_comm(ctx)));
    SUSP_CHECK(ctx, bad_row < 0, SUSP_ERR_INPUT,
               "matrix update: row %lld has entries outside the matrix's pattern",
               csr->row_begin + bad_row);
    SUSP_CHECK(ctx, !bad_any, SUSP_ERR_INPUT,
               "matrix update: entries outside the pattern on another rank");
    return SUSP_OK;
  });
}

int susp_tri_matrix_apply(susp_tri_matrix *A, int nvec, const double *x, double *y) {
  susp_ctx *ctx = A->env->ctx;
  SUSP_CHECK(ctx, nvec >= 1, SUSP_ERR_INPUT, "matrix apply: nvec = %d", nvec);
  return guarded(ctx, __func__, [&]() -> int {
    mv_type X(A->map, (size_t)nvec), Y(A->map, (size_t)nvec);
    mv_from_c(X, x, A->nrows);
    A->A->apply(X, Y);
    mv_to_c(Y, y, A->nrows);
    return SUSP_OK;
  });
}

long long susp_tri_matrix_nnz(const susp_tri_matrix *A) {
  return (long long)A->A->getGlobalNumEntries();
}

void susp_tri_matrix_destroy(susp_tri_matrix **A) {
  if (!A || !*A) return;
  (*A)->env->live--;
  delete *A; // releases the Tpetra objects (RCPs)
  *A = nullptr;
}

int susp_tri_solver_create(susp_tri_matrix *A, const susp_tri_solver_params *p, const int *block,
                           susp_tri_solver **solver) {
  *solver = nullptr;
  susp_ctx *ctx = A->env->ctx;
  SUSP_CHECK(ctx, p->tol > 0 && p->tol < 1, SUSP_ERR_INPUT, "solver tol = %g not in (0, 1)",
             p->tol);
  SUSP_CHECK(ctx, p->max_iterations >= 1 && p->restart >= 1, SUSP_ERR_INPUT,
             "solver max_iterations = %d, restart = %d must be >= 1", p->max_iterations,
             p->restart);
  SUSP_CHECK(ctx, p->krylov != SUSP_TRI_CG || susp_tri_precond_is_symmetric(p->precond),
             SUSP_ERR_INPUT,
             "CG needs a symmetric preconditioner (none, jacobi, sgs, chebyshev, muelu), not %s",
             susp_tri_precond_name(p->precond));
  SUSP_CHECK(ctx,
             p->precond != SUSP_TRI_PREC_SCHWARZ || (p->schwarz_overlap >= 0 &&
                                                     (p->schwarz_inner == SUSP_TRI_SCHWARZ_ILUT ||
                                                      p->schwarz_inner == SUSP_TRI_SCHWARZ_RILUK ||
                                                      p->schwarz_inner == SUSP_TRI_SCHWARZ_KLU2) &&
                                                     (p->schwarz_combine == SUSP_TRI_SCHWARZ_ZERO ||
                                                      p->schwarz_combine == SUSP_TRI_SCHWARZ_ADD)),
             SUSP_ERR_INPUT, "Schwarz: overlap %d (>= 0), inner %d (0 .. 2), combine %d (0 or 1)",
             p->schwarz_overlap, (int)p->schwarz_inner, (int)p->schwarz_combine);
  SUSP_CHECK(ctx,
             p->precond != SUSP_TRI_PREC_SCHUR ||
                 (p->schur_inner == SUSP_TRI_SCHUR_ILUT || p->schur_inner == SUSP_TRI_SCHUR_RILUK ||
                  p->schur_inner == SUSP_TRI_SCHUR_SCHWARZ ||
                  p->schur_inner == SUSP_TRI_SCHUR_BLOCK),
             SUSP_ERR_INPUT, "Schur: inner %d (0 .. 3)", (int)p->schur_inner);
  const int field_blocks =
      p->precond == SUSP_TRI_PREC_SCHUR && p->schur_inner == SUSP_TRI_SCHUR_BLOCK;
  SUSP_CHECK(
      ctx,
      !field_blocks ||
          ((p->schur_block == SUSP_TRI_SCHUR_UPPER || p->schur_block == SUSP_TRI_SCHUR_LOWER ||
            p->schur_block == SUSP_TRI_SCHUR_DIAGONAL) &&
           (int)p->schur_velocity >= 0 && (int)p->schur_velocity <= 3 &&
           (int)p->schur_pressure >= 0 && (int)p->schur_pressure <= 3 &&
           (p->schur_velocity_equations == 1 || p->schur_velocity_equations == 3)),
      SUSP_ERR_INPUT,
      "Schur block: order %d (0 .. 2), velocity / pressure inverse %d / %d (0 .. 3), "
      "velocity equations %d (1 or 3)",
      (int)p->schur_block, (int)p->schur_velocity, (int)p->schur_pressure,
      p->schur_velocity_equations);
  SUSP_CHECK(ctx,
             (int)p->muelu_algorithm >= 0 && (int)p->muelu_algorithm <= 2 &&
                 p->muelu_drop_tol >= 0 && p->muelu_drop_tol < 1,
             SUSP_ERR_INPUT, "MueLu: algorithm %d (0 .. 2), drop tol %g ([0, 1))",
             (int)p->muelu_algorithm, p->muelu_drop_tol);
  const int blocked = p->precond == SUSP_TRI_PREC_TEKO || p->precond == SUSP_TRI_PREC_SCHUR;
  SUSP_CHECK(ctx, !blocked || block, SUSP_ERR_INPUT,
             "the %s preconditioner needs the block partition of the unknowns",
             susp_tri_precond_name(p->precond));
  if (blocked) {
    // block values: 0, 1; and 2 (f, pressure field) for Schur
    const int maxb = p->precond == SUSP_TRI_PREC_SCHUR ? 2 : 1;
    long long bad = -1, counts[3] = {0, 0, 0}, total[3] = {0, 0, 0};
    for (int i = 0; i < A->nrows && bad < 0; i++)
      if (block[i] < 0 || block[i] > maxb)
        bad = i;
      else
        counts[block[i]]++;
    SUSP_CHECK(ctx, bad < 0, SUSP_ERR_INPUT, "block partition: row %lld has block %d (0 .. %d)",
               A->row_begin + bad, block[bad], maxb);
    SUSP_CALL_MPI(ctx, MPI_Allreduce(counts, total, 3, MPI_LONG_LONG, MPI_SUM, susp_ctx_comm(ctx)));
    SUSP_CHECK(ctx, total[0] + total[2] > 0 && total[1] > 0, SUSP_ERR_INPUT,
               "block partition: %lld rows in block 0 and %lld in block 1 (both must be > 0)",
               total[0] + total[2], total[1]);
    SUSP_CHECK(ctx, !field_blocks || (total[0] > 0 && total[2] > 0), SUSP_ERR_INPUT,
               "Schur block: %lld velocity rows (block 0) and %lld pressure rows (block 2) in "
               "f (both must be > 0)",
               total[0], total[2]);
    SUSP_CHECK(ctx, p->precond != SUSP_TRI_PREC_SCHUR || total[1] <= SUSP_TRI_SCHUR_MAX_GLOBAL,
               SUSP_ERR_INPUT, "Schur: %lld global unknowns (block 1), at most %d", total[1],
               (int)SUSP_TRI_SCHUR_MAX_GLOBAL);
  }
  return guarded(ctx, __func__, [&]() -> int {
    std::unique_ptr<susp_tri_solver> s(new susp_tri_solver());
    s->A = A;
    s->p = *p;
    if (blocked)
      for (int i = 0; i < A->nrows; i++) {
        s->block_gids[block[i] == 1].push_back(A->row_begin + i);
        if (block[i] != 1) s->f_is_p.push_back(block[i] == 2);
      }
    SUSP_CALL(ctx, build_precond(s.get()));
    A->env->live++;
    *solver = s.release();
    return SUSP_OK;
  });
}

int susp_tri_solver_rebuild(susp_tri_solver *solver) {
  susp_ctx *ctx = solver->A->env->ctx;
  return guarded(ctx, __func__, [&]() -> int { return build_precond(solver); });
}

int susp_tri_solver_solve(susp_tri_solver *s, int nrhs, const double *b, double *x,
                          susp_tri_result *res) {
  susp_ctx *ctx = s->A->env->ctx;
  std::memset(res, 0, sizeof *res);
  res->reason = SUSP_SOLVER_NOT_RUN;
  SUSP_CHECK(ctx, nrhs >= 1, SUSP_ERR_INPUT, "solve: nrhs = %d", nrhs);
  s->hist.clear();
  s->hist_iter.clear();
  int rc = guarded(ctx, __func__, [&]() -> int {
    const int n = s->A->nrows;
    const susp_tri_solver_params &p = s->p;
    RCP<mv_type> X = rcp(new mv_type(s->A->map, (size_t)nrhs));
    RCP<mv_type> B = rcp(new mv_type(s->A->map, (size_t)nrhs));
    mv_from_c(*X, x, n);
    mv_from_c(*B, b, n);
    RCP<problem_type> problem = rcp(new problem_type(s->A->A, X, B));
    if (s->prec != Teuchos::null) {
      // GMRES: right preconditioning, so Belos' residual is the true one. CG applies the
      // (symmetric) preconditioner the same way from either side; Belos takes it as left.
      if (p.krylov == SUSP_TRI_CG)
        problem->setLeftPrec(s->prec);
      else
        problem->setRightPrec(s->prec);
    }
    TEUCHOS_TEST_FOR_EXCEPTION(!problem->setProblem(), std::runtime_error,
                               "Belos::LinearProblem::setProblem failed");
    RCP<std::ostringstream> out = rcp(new std::ostringstream());
    RCP<Teuchos::ParameterList> pl = rcp(new Teuchos::ParameterList());
    pl->set("Convergence Tolerance", p.tol);
    pl->set("Maximum Iterations", p.max_iterations);
    pl->set("Implicit Residual Scaling", "Norm of Initial Residual");
    if (p.krylov != SUSP_TRI_CG) {
      pl->set("Num Blocks", p.restart);
      pl->set("Maximum Restarts", p.max_iterations / p.restart + 1);
      pl->set("Explicit Residual Scaling", "Norm of Initial Residual");
    }
    if (p.krylov == SUSP_TRI_BLOCK_GMRES) pl->set("Block Size", nrhs);
    if (p.keep_history) {
      pl->set("Verbosity", Belos::Errors + Belos::Warnings + Belos::StatusTestDetails);
      pl->set("Output Style", (int)Belos::Brief);
      pl->set("Output Frequency", 1);
      pl->set("Output Stream", Teuchos::rcp_static_cast<std::ostream>(out));
    } else {
      pl->set("Verbosity", (int)Belos::Errors);
      pl->set("Output Stream", Teuchos::rcp_static_cast<std::ostream>(out));
    }
    RCP<belos_solver> solver;
    switch (p.krylov) {
    case SUSP_TRI_GMRES:
      solver = rcp(new Belos::PseudoBlockGmresSolMgr<SC, mv_type, op_type>(problem, pl));
      break;
    case SUSP_TRI_BLOCK_GMRES:
      solver = rcp(new Belos::BlockGmresSolMgr<SC, mv_type, op_type>(problem, pl));
      break;
    case SUSP_TRI_CG:
      solver = rcp(new Belos::PseudoBlockCGSolMgr<SC, mv_type, op_type>(problem, pl));
      break;
    }
    const double t0 = MPI_Wtime();
    Belos::ReturnType ret = Belos::Unconverged;
    std::string failure;
    try {
      ret = solver->solve();
    } catch (const Belos::BelosError &e) {
      // A Krylov breakdown (orthogonalisation failure, indefinite matrix in CG): an outcome,
      // not an error of the caller. The iterate of the last good step is kept.
      failure = e.what();
    }
    res->solve_seconds = MPI_Wtime() - t0;
    res->iterations = solver->getNumIters();
    try {
      res->achieved_tol = solver->achievedTol();
    } catch (const std::exception &) {
      res->achieved_tol = -1.0;
    }
    // True residual ||b - A x|| / ||b|| per right-hand side, the largest reported.
    mv_type R(s->A->map, (size_t)nrhs);
    s->A->A->apply(*X, R);
    R.update(1.0, *B, -1.0);
    std::vector<SC> rn((size_t)nrhs), bn((size_t)nrhs);
    R.norm2(Teuchos::ArrayView<SC>(rn.data(), nrhs));
    B->norm2(Teuchos::ArrayView<SC>(bn.data(), nrhs));
    double worst = 0.0;
    bool finite = true;
    for (int k = 0; k < nrhs; k++) {
      const double r = bn[k] > 0 ? rn[k] / bn[k] : rn[k];
      finite = finite && std::isfinite(r);
      worst = std::max(worst, r);
    }
    res->residual = finite ? worst : NAN;
    mv_to_c(*X, x, n);
    if (!failure.empty()) {
      res->reason = SUSP_SOLVER_BREAKDOWN;
      snprintf(res->message, sizeof res->message, "%s", failure.substr(0, 250).c_str());
    } else if (!finite) {
      res->reason = SUSP_SOLVER_DIVERGED;
      snprintf(res->message, sizeof res->message, "the residual is not finite");
    } else if (ret == Belos::Converged) {
      res->reason = SUSP_SOLVER_CONVERGED;
    } else if (solver->isLOADetected()) {
      res->reason = SUSP_SOLVER_BREAKDOWN;
      snprintf(res->message, sizeof res->message,
               "loss of accuracy: the implicit residual met the tolerance, the true one did not");
    } else if (res->iterations >= p.max_iterations) {
      res->reason = SUSP_SOLVER_MAX_ITERATIONS;
      snprintf(res->message, sizeof res->message, "%d iterations, relative residual %.3g",
               res->iterations, res->achieved_tol);
    } else {
      res->reason = SUSP_SOLVER_BREAKDOWN;
      snprintf(res->message, sizeof res->message,
               "Belos stopped unconverged after %d of %d iterations", res->iterations,
               p.max_iterations);
    }
    if (p.keep_history) parse_history(out->str(), s->hist_iter, s->hist);
    return SUSP_OK;
  });
  if (rc) return rc;
  if (s->p.keep_history) SUSP_CALL(ctx, share_history(s));
  res->setup_seconds = s->setup_seconds;
  res->nhistory = (int)s->hist.size();
  res->history = s->hist.data();
  res->history_iter = s->hist_iter.data();
  return SUSP_OK;
}

void susp_tri_solver_destroy(susp_tri_solver **solver) {
  if (!solver || !*solver) return;
  (*solver)->A->env->live--;
  delete *solver;
  *solver = nullptr;
}

} // extern "C"
