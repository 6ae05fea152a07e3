#include "evorof/engine/cma_es_selection.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>

#include <nlohmann/json.hpp>

#include "evorof/common/error.h"
#include "evorof/common/options.h"
#include "evorof/common/rng.h"
#include "evorof/search/cma_es.h"

namespace evorof {
namespace {

// a structure's identity: the genome with every parameter set to 0
std::string StructureKey(const Evolvable& controller) {
  std::unique_ptr<Evolvable> copy = controller.Clone();
  copy->SetParameters(std::vector<double>(controller.Parameters().size(), 0.0));
  return copy->Serialize();
}

std::vector<double> Values(const Eigen::VectorXd& x) {
  return std::vector<double>(x.data(), x.data() + x.size());
}

class CmaEsSelection : public Selection {
 public:
  explicit CmaEsSelection(const CmaEsSelectionOptions& o)
      : options_(o), exploration_(MakeGenerationalSelection(o.exploration)) {}

  std::string name() const override { return "cma_es"; }
  bool generational() const override { return true; }

  std::vector<Individual> Breed(const std::vector<Individual>& population,
                                BreedContext& context) override {
    for (Search& search : searches_) {
      search.samples.clear();
      search.ids.clear();
    }
    const std::size_t size = population.size();
    const std::size_t elites =
        std::min<std::size_t>(static_cast<std::size_t>(options_.exploration.elites), size);
    const int children = static_cast<int>(size - elites);
    if (context.structural || children < 2 || explore_) {
      searches_.clear();  // the next exploitation phase starts from the best of its time
      restarts_ = 0;
      if (!explore_) return exploration_->Breed(population, context);
      // a stalled phase ends with a generation of exploration
      explore_ = false;
      BreedContext structural = context;
      structural.structural = true;
      std::vector<Individual> offspring = exploration_->Breed(population, structural);
      context.births = structural.births;
      return offspring;
    }
    if (searches_.empty()) Begin(population, children);
    if (searches_.empty()) return exploration_->Breed(population, context);
    std::vector<Individual> offspring;
    for (Search& search : searches_) {
      // each search's own stream: its first child's birth number is unique to it
      Rng rng(StreamSeed(context.run_seed, context.island, context.generation, *context.next_id,
                         SeedPurpose::kBreed));
      search.samples = search.es.Ask(rng);
      for (const Eigen::VectorXd& x : search.samples) {
        Individual child;
        child.controller = search.structure->Clone();
        child.controller->SetParameters(Values(x));
        child.parents = {search.parent};
        child.id = (*context.next_id)++;
        child.generation = context.generation;
        search.ids.push_back(child.id);
        offspring.push_back(std::move(child));
      }
    }
    return offspring;
  }

  void Merge(std::vector<Individual>& population, std::vector<Individual> offspring) override {
    if (!searches_.empty() && !searches_.front().samples.empty()) {
      double best = -std::numeric_limits<double>::infinity();
      for (Search& search : searches_) {
        // CMA-ES minimises: the cost of a child is its negated fitness (NaN the worst)
        std::vector<double> costs;
        for (std::uint64_t id : search.ids) {
          auto child = std::find_if(offspring.begin(), offspring.end(),
                                    [id](const Individual& c) { return c.id == id; });
          if (child == offspring.end())
            throw std::logic_error("cma_es: a child missing from the offspring");
          costs.push_back(-child->fitness);
          if (!std::isnan(child->fitness)) best = std::max(best, child->fitness);
        }
        search.es.Tell(search.samples, costs);
        search.samples.clear();
        search.ids.clear();
      }
      // stalled: no child better than the phase's best for so many generations
      if (best > phase_best_) {
        phase_best_ = best;
        stalled_ = 0;
      } else if (++stalled_ >= StallLimit()) {
        searches_.clear();  // the next generation starts again from the island's best ...
        if (options_.on_stall == "explore")
          explore_ = true;  // ... after a generation of exploration
        else
          ++restarts_;
      }
    }
    exploration_->Merge(population, std::move(offspring));
  }

  std::string SaveState() const override {
    if (searches_.empty())
      return restarts_ > 0 || explore_
                 ? nlohmann::json({{"restarts", restarts_}, {"explore", explore_}}).dump() + "\n"
                 : std::string();
    nlohmann::json list = nlohmann::json::array();
    for (const Search& search : searches_) {
      nlohmann::json samples = nlohmann::json::array();
      for (const Eigen::VectorXd& x : search.samples) samples.push_back(Values(x));
      list.push_back({{"search", search.es.State()},
                      {"parent", search.parent},
                      {"structure", search.structure->Serialize()},
                      {"samples", samples},
                      {"ids", search.ids}});
    }
    const nlohmann::json state = {{"restarts", restarts_},
                                  {"explore", explore_},
                                  {"phase_best", OptionNumber(phase_best_)},
                                  {"stalled", stalled_},
                                  {"searches", list}};
    return state.dump() + "\n";
  }

  void RestoreState(const std::string& text, const std::string& source,
                    const ControllerLoader& load) override {
    searches_.clear();
    restarts_ = 0;
    explore_ = false;
    if (text.empty()) return;
    auto fail = [&](const std::string& message) {
      throw Error(SourceLocation{source, 0, "cma_es"}, message);
    };
    try {
      const nlohmann::json state = nlohmann::json::parse(text);
      restarts_ = state.at("restarts").get<int>();
      explore_ = state.at("explore").get<bool>();
      if (restarts_ < 0) fail("negative restarts");
      if (!state.contains("searches")) return;  // between a stalled search and its restart
      phase_best_ = std::strtod(state.at("phase_best").get<std::string>().c_str(), nullptr);
      stalled_ = state.at("stalled").get<int>();
      for (const nlohmann::json& s : state.at("searches")) {
        Search search{search::CmaEs::FromState(s.at("search")),
                      load(s.at("structure").get<std::string>(), source),
                      s.at("parent").get<std::uint64_t>(), {}, {}};
        for (const nlohmann::json& x : s.at("samples")) {
          const std::vector<double> values = x.get<std::vector<double>>();
          if (static_cast<int>(values.size()) != search.es.dimension())
            fail("a sample of the wrong size");
          search.samples.push_back(Eigen::Map<const Eigen::VectorXd>(
              values.data(), static_cast<Eigen::Index>(values.size())));
        }
        search.ids = s.at("ids").get<std::vector<std::uint64_t>>();
        if (search.ids.size() != search.samples.size() ||
            search.structure->Parameters().size() !=
                static_cast<std::size_t>(search.es.dimension()))
          fail("the samples, their ids and the structure do not fit the search");
        searches_.push_back(std::move(search));
      }
      if (searches_.empty()) fail("no search");
    } catch (const nlohmann::json::exception& e) {
      fail(std::string("malformed search state: ") + e.what());
    }
  }

 private:
  /// One CMA-ES search over the parameters of one structure.
  struct Search {
    search::CmaEs es;
    std::unique_ptr<Evolvable> structure;  ///< the phase's structure
    std::uint64_t parent = 0;              ///< the member it came from
    std::vector<Eigen::VectorXd> samples;  ///< asked, waiting for their fitness
    std::vector<std::uint64_t> ids;        ///< the children that carry them
  };

  // a phase (or a restart) begins: the best members of up to `structures` distinct structures,
  // best first, each the mean of a search of its own; `children` shared among them
  void Begin(const std::vector<Individual>& population, int children) {
    std::vector<const Individual*> starts;
    std::vector<std::string> keys;
    const int most = std::min(options_.structures, children / 2);
    for (const Individual* member : Ranked(population)) {
      if (static_cast<int>(starts.size()) >= most) break;
      if (member->controller->Parameters().size() < 2) continue;
      std::string key = StructureKey(*member->controller);
      if (std::find(keys.begin(), keys.end(), key) != keys.end()) continue;
      keys.push_back(std::move(key));
      starts.push_back(member);
    }
    const int k = static_cast<int>(starts.size());
    for (int i = 0; i < k; ++i) {
      const std::vector<double> start = starts[static_cast<std::size_t>(i)]->controller->Parameters();
      search::CmaEsOptions es;
      es.population = children / k + (i < children % k ? 1 : 0);
      es.full_covariance_limit = options_.full_covariance_limit;
      searches_.push_back(
          {search::CmaEs(Eigen::Map<const Eigen::VectorXd>(
                             start.data(), static_cast<Eigen::Index>(start.size())),
                         options_.sigma * std::pow(2.0, std::min(restarts_, 20)), es),
           starts[static_cast<std::size_t>(i)]->controller->Clone(),
           starts[static_cast<std::size_t>(i)]->id, {}, {}});
    }
    if (k > 0) phase_best_ = starts[0]->fitness;
    stalled_ = 0;
  }

  int StallLimit() const {
    if (options_.restart_generations > 0) return options_.restart_generations;
    int limit = 0;
    for (const Search& search : searches_)
      limit = std::max(limit, 10 + static_cast<int>(std::ceil(30.0 * search.es.dimension() /
                                                               search.es.population())));
    return limit;
  }

  CmaEsSelectionOptions options_;
  std::unique_ptr<Selection> exploration_;
  std::vector<Search> searches_;  ///< during an exploitation phase, best structure first
  double phase_best_ = 0.0;       ///< the best fitness since the searches began
  int stalled_ = 0;               ///< generations without a better child
  int restarts_ = 0;              ///< in this phase: the step size is doubled each
  bool explore_ = false;          ///< on_stall explore: the next generation explores
};

}  // namespace

std::unique_ptr<Selection> MakeCmaEsSelection(ConfigSection& config, int population_size) {
  CmaEsSelectionOptions o;
  ReadFields(o, config);
  if (o.exploration.elites > population_size - 1)
    throw Error(config.Location("elites"),
                "value " + std::to_string(o.exploration.elites) + " is out of range [0, " +
                    std::to_string(population_size - 1) + "] for a population of " +
                    std::to_string(population_size));
  return std::make_unique<CmaEsSelection>(o);
}

}  // namespace evorof
