#pragma once
// A plan as C99 source that issues its OpenGL ES 1.1 calls, for dropping into an application:
//
//   struct passplan_draw_textures { GLuint A; GLuint B; ... };   // texture names by input
//   typedef void (*passplan_draw_quad_fn)(GLfloat window_z, GLint texture_units,
//                                         GLboolean vertex_color, void *user_data);
//   void passplan_draw(const struct passplan_draw_textures *textures, GLsizei width,
//                      GLsizei height, passplan_draw_quad_fn draw_quad, void *user_data);
//
// (the names follow `function_name`). The function runs the steps in order: per pass it sets
// the texture units (glActiveTexture, glBindTexture, glTexEnvi/f/fv), glColor4ub, the tests,
// fog (glFogf, glFogfv) in plans that have it, blending (glBlendFunc, or
// glBlendFuncSeparateOES / glBlendEquation[Separate]OES from <GLES/glext.h> where the plan
// needs them), dither, logic op and colour mask, then calls
// `draw_quad` once; copies are glCopyTexSubImage2D of the width×height framebuffer, clears
// glClear. GL state is tracked across the function, so a call is issued only where the state
// changes. The generated file's own comment spells out what the caller provides.
//
// A plan that needs what GL ES 1.1 lacks (a constant blend colour) is an InputError, as is a
// function name that is not a C identifier.

#include "compiler/plan.hpp"

#include <string>
#include <vector>

namespace passplan::plan {

std::string emit_c(const Plan& plan, std::string function_name = "passplan_draw");

// The members of the emitted textures struct, in order: each input (plan.textures), each
// temporary in the order of its first copy (with the copy's format), and last, when some unit
// reads no texture, one member for any complete texture.
struct TextureMember {
    enum class Kind { Input, Temporary, AnyTexture };
    Kind kind = Kind::Input;
    std::string name; // the input or temporary; empty for AnyTexture
    TextureFormat format = TextureFormat::Rgba; // a temporary's
};
std::vector<TextureMember> texture_members(const Plan& plan);

} // namespace passplan::plan
