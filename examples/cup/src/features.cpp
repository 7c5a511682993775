#include "cup/features.hpp"

#include "ebnn/error.hpp"

namespace ebnn::cup {

const std::array<std::string, kPredicateCount>& feature_names() {
    static const std::array<std::string, kPredicateCount> names{
        "is_light",   "has_handle",  "made_of_Styrofoam", "upward_concave", "color_blue",
        "color_red",  "color_green", "open_vessel",       "flat_bottom",    "is_expensive"};
    return names;
}

std::vector<std::string> feature_list() { return {feature_names().begin(), feature_names().end()}; }

const std::array<std::string, kInputCount>& input_names() {
    static const std::array<std::string, kInputCount> names{
        "is_light",  "has_handle",  "made_of_Styrofoam", "upward_concave", "color_red",
        "color_green", "open_vessel", "flat_bottom",     "is_expensive"};
    return names;
}

namespace {
std::array<bool, kPredicateCount> truth_values(const CupObject& o) {
    return {o.is_light,          o.has_handle,          o.made_of_Styrofoam,
            o.upward_concave,    o.color == Color::blue, o.color == Color::red,
            o.color == Color::green, o.open_vessel,     o.flat_bottom,
            o.is_expensive};
}
const char* yes_no(bool b) { return b ? "yes" : "no"; }
const char* color_name(Color c) {
    switch (c) {
        case Color::blue: return "blue";
        case Color::red: return "red";
        case Color::green: return "green";
    }
    return "?";
}
}  // namespace

std::map<std::string, bool, std::less<>> facts(const CupObject& o) {
    std::map<std::string, bool, std::less<>> result;
    const auto values = truth_values(o);
    for (std::size_t i = 0; i < kPredicateCount; ++i) result[feature_names()[i]] = values[i];
    return result;
}

Vector encode(const CupObject& o) {
    Vector x(kInputCount);
    x << encode(o.is_light), encode(o.has_handle), encode(o.made_of_Styrofoam), encode(o.upward_concave),
        encode(o.color == Color::red), encode(o.color == Color::green), encode(o.open_vessel),
        encode(o.flat_bottom), encode(o.is_expensive);
    return x;
}

bool is_liftable(const CupObject& o) {
    return (o.is_light && o.has_handle) || (o.made_of_Styrofoam && o.upward_concave);
}
bool holds_liquid(const CupObject& o) { return o.open_vessel && o.flat_bottom; }
bool is_cup(const CupObject& o) { return is_liftable(o) && holds_liquid(o); }

std::string describe(const CupObject& o) {
    std::string s;
    for (const char* part : {yes_no(o.is_light), yes_no(o.has_handle), yes_no(o.made_of_Styrofoam),
                             yes_no(o.upward_concave), color_name(o.color), yes_no(o.open_vessel),
                             yes_no(o.flat_bottom), yes_no(o.is_expensive)}) {
        if (!s.empty()) s += ' ';
        s += part;
    }
    return s;
}

std::vector<LabelledObject> figure1_examples() {
    // is_light, has_handle, made_of_Styrofoam, upward_concave, color,
    // open_vessel, flat_bottom, is_expensive  ->  is_cup?
    return {
        {{true, true, false, false, Color::blue, true, true, true}, true},
        {{false, false, true, true, Color::red, false, true, false}, false},
        {{true, false, true, true, Color::red, true, false, false}, false},
        {{false, false, true, true, Color::green, true, true, false}, true},
    };
}

CupGenerator::CupGenerator(std::uint64_t seed, std::optional<double> positive_fraction, Concept label)
    : rng_(seed), positive_fraction_(positive_fraction), label_(label) {
    if (positive_fraction_ && !(*positive_fraction_ >= 0.0 && *positive_fraction_ <= 1.0))
        throw ConfigError("cup generator: positive_fraction must lie in [0, 1]");
}

CupObject CupGenerator::uniform() {
    CupObject o;
    o.is_light = rng_.below(2) == 1;
    o.has_handle = rng_.below(2) == 1;
    o.made_of_Styrofoam = rng_.below(2) == 1;
    o.upward_concave = rng_.below(2) == 1;
    o.color = static_cast<Color>(rng_.below(3));
    o.open_vessel = rng_.below(2) == 1;
    o.flat_bottom = rng_.below(2) == 1;
    o.is_expensive = rng_.below(2) == 1;
    return o;
}

CupObject CupGenerator::next() {
    if (!positive_fraction_) return uniform();
    const bool want = rng_.uniform() < *positive_fraction_;
    // The rarest class, cups, is ~11% of uniform objects: ~9 draws on average.
    for (;;) {
        CupObject o = uniform();
        if (label_(o) == want) return o;
    }
}

std::vector<CupObject> CupGenerator::draw(std::size_t n) {
    std::vector<CupObject> out;
    out.reserve(n);
    for (std::size_t i = 0; i < n; ++i) out.push_back(next());
    return out;
}

}  // namespace ebnn::cup
