#pragma once
// Whether bindings cover what a plan reads, and the one wording of a missing binding that
// the executor, the references and the checks before a run share; a bound input as the plan
// binds it.

#include "compiler/plan.hpp"
#include "runtime/image.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace passplan::runtime {

// The name that binds the primary (vertex) colour.
inline constexpr std::string_view primary_color_name = "color";
// The name that binds the fog coordinate of passes with fog (its red channel, k meaning k/255).
inline constexpr std::string_view fog_coordinate_name = "fog_coordinate";

// The first of `texture_names` (then `color` and `fog_coordinate`, when needed) that
// `bindings` lacks.
std::optional<std::string> first_unbound_input(const Bindings& bindings, const std::vector<std::string>& texture_names,
                                               bool needs_primary_color, bool needs_fog_coordinate = false);

// "no binding for texture 'C'", "no binding for the primary colour" (for `color`), "no
// binding for the fog coordinate" (for `fog_coordinate`).
std::string unbound_input_message(std::string_view name);

// Throws InputError "no binding for texture 'C'" for the first name of
// `texture_names` without a texture, or for a missing primary colour when it is needed.
void check_bindings_cover(const Bindings& bindings, const std::vector<std::string>& texture_names,
                          bool needs_primary_color, bool needs_fog_coordinate = false);

// The base format input `name` is read as (Plan::texture_formats): the plan's, or the bound
// texture's own. The texels are the same either way; the runtime and the GL backend both
// read inputs by it.
TextureFormat planned_base_format(const plan::Plan& plan, const std::string& name, const Texture& bound);

} // namespace passplan::runtime
