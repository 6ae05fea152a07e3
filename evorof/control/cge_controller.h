#pragma once
// What the CGE-based controllers (ann, snn) share: the genome, its
// initialisation, mutation and crossover, and the [controller] keys for them.

#include <array>
#include <initializer_list>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "evorof/common/options.h"
#include "evorof/control/evolvable.h"
#include "evorof/genome/genome.h"
#include "evorof/genome/mutation.h"
#include "evorof/genome/text_format.h"

namespace evorof {

/// Evolution settings of a CGE controller, read from [controller].
struct CgeOptions {
  bool hidden = true;                      ///< hidden neurons allowed (false: a perceptron)
  bool recurrent = false;                  ///< recurrent jumpers allowed
  std::string initialization = "minimal";  ///< "minimal", "hidden-layer" or "eant"
  int hidden_layer_size = 2;               ///< hidden-layer: number of hidden neurons
  bool hidden_layer_direct = false;        ///< hidden-layer: outputs also linked to the inputs
  int eant_mutations = 3;                  ///< eant: structural mutations of the minimal genome
  WeightMutationOptions weights;
  StructuralMutationOptions structure;
  double crossover_other_disjoint = 0.0;  ///< chance a part only the less fit parent has is kept

  /// Every key once: [controller] keys, the settings of saved genomes (so a loaded
  /// controller evolves on as configured) and docs/controllers.md's table
  /// (evorof/common/options.h); defaults are the members' (the mutation ones in
  /// evorof/genome/mutation.h).
  template <class Visitor>
  void Fields(Visitor& v) {
    v.Boolean("hidden", hidden,
              "hidden neurons allowed; `false` keeps a perceptron (no `add_subgenome`)");
    v.Boolean("recurrent", recurrent,
              "recurrent jumpers allowed; `false` keeps the network feed-forward; `true` unless "
              "set for a task whose inputs leave out state it depends on (pole_double_nonmarkov)");
    v.Choice("initialization", initialization, {"minimal", "hidden-layer", "eant"},
             "initial genome: every input and the bias linked to every output; or one hidden "
             "layer; or minimal plus `eant_mutations` random structural mutations");
    v.Integer("hidden_layer_size", hidden_layer_size, 1, 10000,
              "`hidden-layer`: number of hidden neurons");
    v.Boolean("hidden_layer_direct", hidden_layer_direct,
              "`hidden-layer`: outputs also linked directly to the inputs");
    v.Integer("eant_mutations", eant_mutations, 0, 1000,
              "`eant`: structural mutations applied to each initial genome (their links get "
              "random weights)");
    v.Number("initial_weight_range", weights.initial_range, 0.0, 1000.0,
             "initial and replacement weights uniform in [−r, r)");
    v.Number("weight_limit", weights.limit, 0.001, 1e6, "weights are clamped to [−limit, limit]");
    v.Number("weight_mutation_probability", weights.probability, 0.0, 1.0,
             "per gene and mutation: chance its weight changes");
    v.Number("weight_sigma", weights.sigma, 0.0, 1000.0,
             "standard deviation of the Gaussian weight perturbation");
    v.Number("weight_replace_probability", weights.replace_probability, 0.0, 1.0,
             "of a changed weight: chance it is drawn anew instead of perturbed");
    v.Number("add_forward_jumper_probability", structure.add_forward_probability, 0.0, 1.0,
             "per structural mutation: add a forward jumper (weight 0)");
    v.Number("add_recurrent_jumper_probability", structure.add_recurrent_probability, 0.0, 1.0,
             "per structural mutation: add a recurrent jumper (weight 0); only with "
             "`recurrent = true`");
    v.Boolean("recurrent_self", structure.recurrent_self,
              "a recurrent jumper may link a neuron to itself");
    v.Number("add_subgenome_probability", structure.add_subgenome_probability, 0.0, 1.0,
             "per structural mutation: add a hidden neuron (only with `hidden = true`)");
    v.Number("subgenome_input_fraction", structure.subgenome_input_fraction, 0.0, 1.0,
             "chance each network input feeds a new neuron (at least one does; the bias always)");
    v.Number("remove_gene_probability", structure.remove_gene_probability, 0.0, 1.0,
             "per structural mutation: remove one link or hidden subtree");
    v.Number("crossover_other_disjoint", crossover_other_disjoint, 0.0, 1.0,
             "crossover: chance each part only the less fit parent has is kept (0: NEAT's rule, "
             "the fitter parent's structure)");
  }
};

/// Reads the keys of CgeOptions from `config` (see docs/controllers.md); `recurrent`
/// defaults to the shape's needs_memory.
CgeOptions ReadCgeOptions(ConfigSection& config, const ControllerShape& shape);
/// The CGE options of a saved genome, from its `cge.<key>` settings (absent keys keep
/// their defaults, as in genomes of earlier versions); the other settings, which belong
/// to the controller type, are returned in `own`.
CgeOptions SplitCgeSettings(const GenomeText& parsed, std::vector<TextSetting>& own);

/// The settings of a saved genome: the CGE options returned, the controller type's own
/// into `own` (an options struct with Fields). A setting that is neither is an error
/// naming the source, the line and the key.
template <class Own>
CgeOptions LoadCgeOptions(const GenomeText& parsed, Own& own) {
  std::vector<TextSetting> own_settings;
  const CgeOptions options = SplitCgeSettings(parsed, own_settings);
  FieldsFromText(own, own_settings, parsed.source);
  return options;
}

/// A controller whose genome is a CGE genome.
class CgeController : public Evolvable {
 public:
  void Initialize(Rng& rng) override;
  void Mutate(Rng& rng, bool structural) override;
  std::unique_ptr<Evolvable> Crossover(const Evolvable& other, Rng& rng) const override;
  std::size_t size() const override { return genome_.genes.size(); }
  ControllerShape shape() const override { return {genome_.inputs, genome_.outputs}; }
  /// The weights of every link (every gene but the top-level output neurons, whose weight
  /// is ignored); neuron parameters are not among them.
  std::vector<double> Parameters() const override;
  void SetParameters(const std::vector<double>& values) override;

  const Genome& genome() const { return genome_; }
  /// Replaces the genome (which must be valid and of the same shape) and rebuilds the network.
  void SetGenome(Genome genome);
  const CgeOptions& options() const { return options_; }

 protected:
  CgeController(const CgeOptions& options, const ControllerShape& shape);
  /// Recompiles the network after the genome changed; `structure` is false
  /// when only weights or neuron parameters changed.
  virtual void Rebuild(bool structure) = 0;
  /// The CGE options as genome settings `cge.<key> value` (after the type's own settings).
  std::vector<std::pair<std::string, std::string>> CgeSettings() const;
  /// Neuron parameters a new neuron starts with.
  virtual std::array<double, kNeuronParameters> NewNeuronParameters() const { return {}; }
  /// Parametric mutation beyond the weights (neuron parameters).
  virtual void MutateParameters(Rng&) {}

  Genome genome_;
  CgeOptions options_;
};

}  // namespace evorof
