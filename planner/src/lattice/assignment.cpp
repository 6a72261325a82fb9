#include "lattice/assignment.h"

#include <glpk.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <utility>
#include <numeric>
#include <stdexcept>

namespace rearrange::lattice {
namespace {

// Loads from bins, then relabel bins by non-increasing load (ties by first item) so that the
// result does not depend on which symmetric optimum a solver happened to return.
BottleneckAssignment finish(const std::vector<std::int64_t>& w, int bins, std::vector<int> bin,
                            bool optimal, const char* method) {
  std::vector<std::int64_t> load(bins, 0);
  std::vector<int> first(bins, static_cast<int>(w.size()));
  for (std::size_t i = 0; i < w.size(); ++i) {
    load[bin[i]] += w[i];
    first[bin[i]] = std::min(first[bin[i]], static_cast<int>(i));
  }
  std::vector<int> order(bins);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return load[a] != load[b] ? load[a] > load[b] : first[a] < first[b];
  });
  std::vector<int> relabel(bins);
  for (int r = 0; r < bins; ++r) relabel[order[r]] = r;
  BottleneckAssignment out;
  out.bin.resize(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) out.bin[i] = relabel[bin[i]];
  out.load.resize(bins);
  for (int r = 0; r < bins; ++r) out.load[r] = load[order[r]];
  out.min_load = out.load.back();
  out.proved_optimal = optimal;
  out.method = method;
  return out;
}

void check(const std::vector<std::int64_t>& w, int bins) {
  if (bins < 1) throw std::invalid_argument("assignBottleneck: bins must be >= 1");
  for (std::int64_t x : w)
    if (x < 1) throw std::invalid_argument("assignBottleneck: weights must be >= 1");
}

struct CallbackData {
  const std::vector<double>* start = nullptr;  // incumbent, GLPK column order
  bool offered = false;
  const std::function<bool()>* should_stop = nullptr;
};

// Hands GLPK the greedy assignment once, so it prunes with it from the root on, and ends the
// branch and bound when the caller must stop (GLPK calls back at every node).
void callback(glp_tree* tree, void* info) {
  auto* data = static_cast<CallbackData*>(info);
  if (*data->should_stop && (*data->should_stop)()) {
    glp_ios_terminate(tree);
    return;
  }
  if (glp_ios_reason(tree) != GLP_IHEUR || data->offered) return;
  data->offered = true;
  glp_ios_heur_sol(tree, data->start->data() - 1);  // GLPK arrays are 1-based
}

}  // namespace

BottleneckAssignment assignGreedy(const std::vector<std::int64_t>& w, int bins) {
  check(w, bins);
  std::vector<int> order(w.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return w[a] > w[b]; });
  // lightest bin first, lowest index among equals: O(n log bins) for up to 1024 bins and
  // hundreds of thousands of cycles
  using Bin = std::pair<std::int64_t, int>;
  std::priority_queue<Bin, std::vector<Bin>, std::greater<Bin>> lightest;
  for (int b = 0; b < bins; ++b) lightest.push({0, b});
  std::vector<int> bin(w.size(), 0);
  for (int i : order) {
    const auto [load, b] = lightest.top();
    lightest.pop();
    bin[i] = b;
    lightest.push({load + w[i], b});
  }
  return finish(w, bins, bin, static_cast<int>(w.size()) <= bins, "greedy");
}

BottleneckAssignment assignBottleneck(const std::vector<std::int64_t>& w, int bins,
                                      double ilp_time_limit_s,
                                      const std::function<bool()>& should_stop) {
  check(w, bins);
  const int n = static_cast<int>(w.size());
  if (n <= bins) {
    // one cycle per buffer, heaviest first; the rest of the buffers stay idle
    BottleneckAssignment g = assignGreedy(w, bins);
    g.method = "one_per_bin";
    return g;
  }
  const BottleneckAssignment greedy = assignGreedy(w, bins);
  const std::int64_t total = std::accumulate(w.begin(), w.end(), std::int64_t{0});
  // the LP bound floor(total / bins) reached: nothing to prove
  if (greedy.min_load == total / bins) {
    BottleneckAssignment g = greedy;
    g.proved_optimal = true;
    g.method = "greedy_at_bound";
    return g;
  }
  // GLPK's simplex cannot be interrupted and slows down badly on huge models: past this size
  // (only many-cycle instances reach it) the greedy assignment stands unproven
  if (static_cast<std::int64_t>(n) * bins > kMaxIlpColumns || (should_stop && should_stop()))
    return greedy;

  glp_prob* lp = glp_create_prob();
  glp_set_obj_dir(lp, GLP_MAX);
  // columns: x_ib at 1 + i * bins + b, then z
  const int nx = n * bins, z = nx + 1;
  glp_add_cols(lp, nx + 1);
  for (int c = 1; c <= nx; ++c) glp_set_col_kind(lp, c, GLP_BV);
  glp_set_col_kind(lp, z, GLP_IV);
  glp_set_col_bnds(lp, z, GLP_DB, 0, static_cast<double>(total / bins));
  glp_set_obj_coef(lp, z, 1.0);
  const auto x = [&](int i, int b) { return 1 + i * bins + b; };

  std::vector<int> idx(1);
  std::vector<double> val(1);
  const auto addRow = [&](int type, double lo, double hi) {
    const int r = glp_add_rows(lp, 1);
    glp_set_row_bnds(lp, r, type, lo, hi);
    glp_set_mat_row(lp, r, static_cast<int>(idx.size()) - 1, idx.data(), val.data());
    idx.resize(1);
    val.resize(1);
  };
  const auto term = [&](int col, double coef) {
    idx.push_back(col);
    val.push_back(coef);
  };
  // each item in exactly one bin
  for (int i = 0; i < n; ++i) {
    for (int b = 0; b < bins; ++b) term(x(i, b), 1.0);
    addRow(GLP_FX, 1.0, 1.0);
  }
  // load_b - load_{b+1} >= 0
  for (int b = 0; b + 1 < bins; ++b) {
    for (int i = 0; i < n; ++i) {
      term(x(i, b), static_cast<double>(w[i]));
      term(x(i, b + 1), -static_cast<double>(w[i]));
    }
    addRow(GLP_LO, 0.0, 0.0);
  }
  // load_{bins-1} - z >= 0: with the ordering, z is the smallest load
  for (int i = 0; i < n; ++i) term(x(i, bins - 1), static_cast<double>(w[i]));
  term(z, -1.0);
  addRow(GLP_LO, 0.0, 0.0);

  // the greedy incumbent in column order (its bins are already sorted by load)
  std::vector<double> start(nx + 1, 0.0);
  for (int i = 0; i < n; ++i) start[x(i, greedy.bin[i]) - 1] = 1.0;
  start[z - 1] = static_cast<double>(greedy.min_load);
  CallbackData data{&start, false, &should_stop};

  glp_smcp smcp;
  glp_init_smcp(&smcp);
  smcp.msg_lev = GLP_MSG_OFF;
  glp_iocp iocp;
  glp_init_iocp(&iocp);
  iocp.msg_lev = GLP_MSG_OFF;
  iocp.presolve = GLP_OFF;  // the callback's incumbent is in the original columns
  iocp.cb_func = callback;
  iocp.cb_info = &data;
  iocp.tm_lim = static_cast<int>(std::clamp(ilp_time_limit_s, 0.001, 3600.0) * 1000.0);

  BottleneckAssignment out = greedy;
  if (glp_simplex(lp, &smcp) == 0 && glp_get_status(lp) == GLP_OPT) {
    const int rc = glp_intopt(lp, &iocp);
    const int status = glp_mip_status(lp);
    if ((rc == 0 || rc == GLP_ETMLIM || rc == GLP_ESTOP) && (status == GLP_OPT || status == GLP_FEAS)) {
      std::vector<int> bin(n, 0);
      for (int i = 0; i < n; ++i)
        for (int b = 0; b < bins; ++b)
          if (glp_mip_col_val(lp, x(i, b)) > 0.5) bin[i] = b;
      const bool optimal = rc == 0 && status == GLP_OPT;
      BottleneckAssignment ilp = finish(w, bins, bin, optimal, optimal ? "ilp" : "ilp_time_limit");
      if (ilp.min_load >= greedy.min_load) out = ilp;
    }
  }
  glp_delete_prob(lp);
  return out;
}

}  // namespace rearrange::lattice
