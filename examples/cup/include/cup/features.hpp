#pragma once
// The cup world of paper Fig. 1: eight object features (color has three
// values), the target concept of Fig. 1(b), the four examples of Fig. 1(a),
// and a seeded generator of labelled objects.
//
// Symbolically, an object is a set of ten feature predicates: the seven
// binary features and color_blue, color_red, color_green.
//
// Network encoding (Mitchell, Machine Learning §12.4): every proposition,
// feature or concept, is 0.8 when true and 0.2 when false. Color enters the
// networks as two inputs, color_red and color_green (blue: neither). A full
// one-hot code would make the three color inputs sum to a constant on every
// object, so the nets could use them as a second bias, and the slopes along
// that never-seen direction would be arbitrary instead of near zero.
// An object is thus a vector of kInputCount = 9 values.
#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ebnn/random.hpp"
#include "ebnn/types.hpp"

namespace ebnn::cup {

inline constexpr double kTrue = 0.8;
inline constexpr double kFalse = 0.2;
inline constexpr double encode(bool b) { return b ? kTrue : kFalse; }
/// Decision threshold halfway between the two codes.
inline constexpr bool decode(double v) { return v > 0.5 * (kTrue + kFalse); }

enum class Color { blue, red, green };

struct CupObject {
    bool is_light = false;
    bool has_handle = false;
    bool made_of_Styrofoam = false;
    bool upward_concave = false;
    Color color = Color::blue;
    bool open_vessel = false;
    bool flat_bottom = false;
    bool is_expensive = false;
};

inline constexpr std::size_t kPredicateCount = 10;
inline constexpr Index kInputCount = 9;

/// The feature predicates a rule file may use, in Fig. 1 order.
const std::array<std::string, kPredicateCount>& feature_names();

/// feature_names() as the list HornTheory::parse and load take.
std::vector<std::string> feature_list();

/// Names of the network inputs, in input-vector order.
const std::array<std::string, kInputCount>& input_names();

/// The feature predicates of `o` by name (the facts EBL reasons from).
std::map<std::string, bool, std::less<>> facts(const CupObject& o);

/// 9-vector of 0.8/0.2 codes in input_names() order.
Vector encode(const CupObject& o);

// The target concept, Fig. 1(b).
bool is_liftable(const CupObject& o);
bool holds_liquid(const CupObject& o);
bool is_cup(const CupObject& o);

/// One row of Fig. 1(a) as printed, e.g. "yes yes no no blue yes yes yes".
std::string describe(const CupObject& o);

struct LabelledObject {
    CupObject object;
    bool is_cup;
};

/// The four training examples of Fig. 1(a), exactly as printed.
std::vector<LabelledObject> figure1_examples();

/// A concept: the true one of Fig. 1(b), or what a rule file says (domain_theory.hpp).
using Concept = std::function<bool(const CupObject&)>;

/// Draws objects with each binary feature true with probability 1/2 and a
/// uniform color. With `positive_fraction`, first draws the class (`label`
/// true with that probability) and then an object of that class by
/// rejection, so that small training sets contain both classes.
class CupGenerator {
public:
    CupGenerator(std::uint64_t seed, std::optional<double> positive_fraction, Concept label = is_cup);
    CupObject next();
    std::vector<CupObject> draw(std::size_t n);

private:
    CupObject uniform();
    Rng rng_;
    std::optional<double> positive_fraction_;
    Concept label_;
};

}  // namespace ebnn::cup
