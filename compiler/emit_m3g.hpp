#pragma once
// A plan as a Java class that builds its M3G 1.1 (JSR 184) objects, for an application that
// renders in immediate mode:
//
//   public final class PassplanPlan {
//       public static final boolean DITHER;            // bind the target with Graphics3D.DITHER
//       public static final class Step {               // a pass or a clear
//           public final Appearance appearance;        // a pass: render the quad with it
//           public final Background clear;             // a clear: Graphics3D.clear(clear)
//           public final boolean vertexColor;          // the quad's colours are the `color` input
//           public final int defaultColor;             // else VertexBuffer.setDefaultColor(this)
//           public final float windowDepth;            // the quad's window z
//       }
//       public static Step[] steps(Image2D A, Image2D B, ...);
//   }
//
// Each pass is an Appearance: a Texture2D per unit (FUNC_REPLACE, FUNC_MODULATE, FUNC_DECAL,
// FUNC_BLEND with its blend colour, FUNC_ADD; base-level nearest filtering, clamped), and a
// CompositingMode with the blend preset, alpha threshold, depth test, write enables and depth
// offset; a Fog where the pass fogs. M3G's presets are fixed factor pairs (as M3G
// implementations on GL set them): REPLACE (blending off, or ONE, ZERO), ALPHA (SRC_ALPHA,
// ONE_MINUS_SRC_ALPHA), ALPHA_ADD (SRC_ALPHA, ONE), MODULATE (ZERO, SRC_COLOR) and
// MODULATE_X2 (DST_COLOR, SRC_COLOR).
//
// A plan that needs what M3G lacks is an InputError naming the step and what it needs: GL
// COMBINE, a unit without a texture, copies to temporaries, other blend factors or
// equations, stencil, scissor, logic ops, an alpha test other than GEQUAL, a depth test other
// than LEQUAL, EXP2 fog, colour masks that split red, green and blue, dithering in some passes
// only, clears of stencil or of depth to other than 1. So is a class name that is not a Java
// identifier.

#include "compiler/plan.hpp"

#include <string>

namespace passplan::plan {

std::string emit_m3g(const Plan& plan, const std::string& class_name = "PassplanPlan");

// The class name an output file asks for: FILE's stem when FILE ends in ".java" and the stem
// is a Java identifier (javac wants a public class in a file of its name), else PassplanPlan.
std::string m3g_class_name_for(const std::string& output_path);

} // namespace passplan::plan
