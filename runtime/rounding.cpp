#include "runtime/rounding.hpp"

namespace passplan::runtime {

std::string_view rounding_model_summary(RoundingModel model) {
    switch (model) {
    case RoundingModel::Llvmpipe:
        return "texture stages round to nearest (ADD_SIGNED in float); blend products by mul_norm, added with "
               "saturation; narrow formats store by dropping bits; no dithering";
    case RoundingModel::Truncate: return "every unit floors once at its output";
    case RoundingModel::Swrast: return "every 8-bit product as (a*(b+1))>>8, sums saturating";
    case RoundingModel::Exact: break;
    }
    return "every unit rounds to nearest once at its output (ADD_SIGNED ties half up)";
}

} // namespace passplan::runtime
