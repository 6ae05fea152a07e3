#include "evorof/engine/cma_es_selection.h"

#include <algorithm>
#include <optional>

#include <nlohmann/json.hpp>

#include "evorof/common/error.h"
#include "evorof/common/options.h"
#include "evorof/common/rng.h"
#include "evorof/search/cma_es.h"

namespace evorof {
namespace {

class CmaEsSelection : public Selection {
 public:
  explicit CmaEsSelection(const CmaEsSelectionOptions& o)
      : options_(o), exploration_(MakeGenerationalSelection(o.exploration)) {}

  std::string name() const override { return "cma_es"; }
  bool generational() const override { return true; }

  std::vector<Individual> Breed(const std::vector<Individual>& population,
                                BreedContext& context) override {
    samples_.clear();
    ids_.clear();
    const std::size_t size = population.size();
    const std::size_t elites =
        std::min<std::size_t>(static_cast<std::size_t>(options_.exploration.elites), size);
    const int children = static_cast<int>(size - elites);
    if (context.structural || children < 2) {
      search_.reset();  // the next exploitation phase starts from the best of its time
      return exploration_->Breed(population, context);
    }
    if (!search_) {
      // a phase begins: the best structure's parameters are the search's mean
      const Individual& best = *Ranked(population).front();
      const std::vector<double> start = best.controller->Parameters();
      if (start.size() < 2) return exploration_->Breed(population, context);
      structure_ = best.controller->Clone();
      parent_ = best.id;
      search::CmaEsOptions es;
      es.population = children;
      es.full_covariance_limit = options_.full_covariance_limit;
      search_.emplace(Eigen::Map<const Eigen::VectorXd>(start.data(),
                                                        static_cast<Eigen::Index>(start.size())),
                      options_.sigma, es);
    }
    Rng rng(StreamSeed(context.run_seed, context.island, context.generation, *context.next_id,
                       SeedPurpose::kBreed));
    samples_ = search_->Ask(rng);
    std::vector<Individual> offspring;
    for (const Eigen::VectorXd& x : samples_) {
      Individual child;
      child.controller = structure_->Clone();
      child.controller->SetParameters(std::vector<double>(x.data(), x.data() + x.size()));
      child.parents = {parent_};
      child.id = (*context.next_id)++;
      child.generation = context.generation;
      ids_.push_back(child.id);
      offspring.push_back(std::move(child));
    }
    return offspring;
  }

  void Merge(std::vector<Individual>& population, std::vector<Individual> offspring) override {
    if (search_ && !samples_.empty()) {
      // CMA-ES minimises: the cost of a child is its negated fitness (NaN the worst)
      std::vector<double> costs;
      for (std::uint64_t id : ids_) {
        auto child = std::find_if(offspring.begin(), offspring.end(),
                                  [id](const Individual& c) { return c.id == id; });
        if (child == offspring.end())
          throw std::logic_error("cma_es: a child missing from the offspring");
        costs.push_back(-child->fitness);
      }
      search_->Tell(samples_, costs);
      samples_.clear();
      ids_.clear();
    }
    exploration_->Merge(population, std::move(offspring));
  }

  std::string SaveState() const override {
    if (!search_) return {};
    nlohmann::json samples = nlohmann::json::array();
    for (const Eigen::VectorXd& x : samples_)
      samples.push_back(std::vector<double>(x.data(), x.data() + x.size()));
    const nlohmann::json state = {{"search", search_->State()},
                                  {"parent", parent_},
                                  {"structure", structure_->Serialize()},
                                  {"samples", samples},
                                  {"ids", ids_}};
    return state.dump() + "\n";
  }

  void RestoreState(const std::string& text, const std::string& source,
                    const ControllerLoader& load) override {
    search_.reset();
    structure_.reset();
    samples_.clear();
    ids_.clear();
    if (text.empty()) return;
    try {
      const nlohmann::json state = nlohmann::json::parse(text);
      search_.emplace(search::CmaEs::FromState(state.at("search")));
      parent_ = state.at("parent").get<std::uint64_t>();
      structure_ = load(state.at("structure").get<std::string>(), source);
      for (const nlohmann::json& x : state.at("samples")) {
        const std::vector<double> values = x.get<std::vector<double>>();
        if (static_cast<int>(values.size()) != search_->dimension())
          throw Error(SourceLocation{source, 0, "cma_es"}, "a sample of the wrong size");
        samples_.push_back(Eigen::Map<const Eigen::VectorXd>(
            values.data(), static_cast<Eigen::Index>(values.size())));
      }
      ids_ = state.at("ids").get<std::vector<std::uint64_t>>();
      if (ids_.size() != samples_.size() ||
          structure_->Parameters().size() != static_cast<std::size_t>(search_->dimension()))
        throw Error(SourceLocation{source, 0, "cma_es"},
                    "the samples, their ids and the structure do not fit the search");
    } catch (const nlohmann::json::exception& e) {
      throw Error(SourceLocation{source, 0, "cma_es"},
                  std::string("malformed search state: ") + e.what());
    }
  }

 private:
  CmaEsSelectionOptions options_;
  std::unique_ptr<Selection> exploration_;
  std::optional<search::CmaEs> search_;     ///< during an exploitation phase
  std::unique_ptr<Evolvable> structure_;   ///< the phase's structure
  std::uint64_t parent_ = 0;               ///< the member it came from
  std::vector<Eigen::VectorXd> samples_;   ///< asked, waiting for their fitness
  std::vector<std::uint64_t> ids_;         ///< the children that carry them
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
