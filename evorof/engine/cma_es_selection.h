#pragma once
// The `cma_es` selection scheme: EANT's two phases with CMA-ES as the exploitation phase
// (docs/configuration.md, "[selection]"). In an exploration generation (structural, the
// [evolution] phases) it breeds as `generational` does, structural mutation included; an
// exploitation phase optimises the parameters (Evolvable::Parameters: link weights, a sine's
// genes) of the island's best structure at the phase's start with CMA-ES
// (evorof/search/cma_es.h): each generation's children are that structure with the
// parameters CMA-ES asks for, the population the `elites` plus them, and their fitness is
// what CMA-ES is told; with `structures` > 1 the best members of as many distinct structures
// each get a search of their own. A search that stalls starts again from the island's best with a
// doubled step size (restart_generations). The search's state is the scheme's state in the island text, so a run
// resumes to the byte.

#include <memory>
#include <string>

#include "evorof/common/config_section.h"
#include "evorof/engine/selection.h"

namespace evorof {

/// The keys of `cma_es` selection ([selection]), each once: the `generational` keys for the
/// exploration generations, and the search's.
struct CmaEsSelectionOptions {
  GenerationalOptions exploration;
  double sigma = 0.5;
  int full_covariance_limit = 100;
  int restart_generations = 0;
  int structures = 1;
  std::string on_stall = "restart";
  template <class Visitor>
  void Fields(Visitor& v) {
    exploration.Fields(v);
    v.Number("sigma", sigma, 1e-9, 1e9,
             "exploitation: CMA-ES's initial step size, in the parameters' units (a sine's genes "
             "lie in [0, 1])");
    v.Integer("full_covariance_limit", full_covariance_limit, 2, 100000,
              "exploitation: parameters up to which the covariance is a full matrix (O(n^2) per "
              "child); above, diagonal (sep-CMA-ES, O(n))");
    v.Integer("restart_generations", restart_generations, 0, 1000000000,
              "exploitation: a search whose best child has not improved on the phase's best for "
              "this many generations starts again from the island's best with twice the step "
              "size of the last start (0: 10 + 30 n / children for n parameters, Hansen's "
              "stagnation rule)");
    v.Choice("on_stall", on_stall, {"restart", "explore"},
             "exploitation: what a stalled search does: `restart` from the island's best with "
             "twice the step size, or `explore`: the phase ends with one generation bred as in "
             "exploration (structural mutation), after which a new phase begins (EANT's "
             "exploitation until convergence, whatever the [evolution] phase lengths)");
    v.Integer("structures", structures, 1, 1000000,
              "exploitation: searches side by side, one for each of the best this many distinct "
              "structures of the population at the phase's start (EANT's exploitation of "
              "several structures), the children shared among them (at least two each)");
  }
};

/// The `cma_es` scheme with its keys read from `config`, for islands of `population_size`.
std::unique_ptr<Selection> MakeCmaEsSelection(ConfigSection& config, int population_size);

}  // namespace evorof
