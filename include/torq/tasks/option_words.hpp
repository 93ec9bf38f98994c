#pragma once
// The words that name the solver choices, shared by task files and the command line so
// that both accept the same spellings and say the same thing about a wrong one.
#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "torq/solvers/solver_settings.hpp"
#include "torq/transcription/dynamics_formulation.hpp"

namespace torq {

template <typename Value>
struct OptionWord {
  const char* text;
  Value value;
};

inline constexpr std::array<OptionWord<SolverBackend>, 2> kSolverWords{
    {{"ipopt", SolverBackend::Ipopt}, {"torq", SolverBackend::Torq}}};
inline constexpr std::array<OptionWord<DynamicsFormulation>, 2> kDynamicsWords{
    {{"forward", DynamicsFormulation::Forward}, {"inverse", DynamicsFormulation::Inverse}}};
inline constexpr std::array<OptionWord<HessianApproximation>, 2> kHessianWords{
    {{"exact", HessianApproximation::Exact},
     {"limited-memory", HessianApproximation::LimitedMemory}}};
inline constexpr std::array<OptionWord<MuStrategy>, 2> kMuStrategyWords{
    {{"monotone", MuStrategy::Monotone}, {"adaptive", MuStrategy::Adaptive}}};
inline constexpr std::array<OptionWord<MuOracle>, 3> kMuOracleWords{
    {{"quality-function", MuOracle::QualityFunction},
     {"probing", MuOracle::Probing},
     {"loqo", MuOracle::Loqo}}};
inline constexpr std::array<OptionWord<Corrector>, 2> kCorrectorWords{
    {{"none", Corrector::None}, {"affine", Corrector::Affine}}};
/// Whether the NLP is scaled by physical magnitudes (SolverSettings::physical_scaling).
inline constexpr std::array<OptionWord<bool>, 2> kScalingWords{
    {{"gradient", false}, {"physical", true}}};

/// The value `text` names, or nothing.
template <typename Value, std::size_t N>
std::optional<Value> parse_option_word(const std::array<OptionWord<Value>, N>& words,
                                       std::string_view text) {
  for (const OptionWord<Value>& word : words)
    if (text == word.text) return word.value;
  return std::nullopt;
}

/// The word that names `value` (every value of the enums above has one).
template <typename Value, std::size_t N>
constexpr const char* option_word_text(const std::array<OptionWord<Value>, N>& words, Value value) {
  for (const OptionWord<Value>& word : words)
    if (word.value == value) return word.text;
  return "";
}

/// "a, b or c", each word in `quote`s.
template <typename Value, std::size_t N>
std::string list_option_words(const std::array<OptionWord<Value>, N>& words,
                              std::string_view quote = "") {
  std::string list;
  for (std::size_t i = 0; i < N; ++i) {
    if (i > 0) list += i + 1 == N ? " or " : ", ";
    list += std::string(quote) + words[i].text + std::string(quote);
  }
  return list;
}

}  // namespace torq
