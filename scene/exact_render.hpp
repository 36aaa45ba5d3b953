#pragma once
// The exact render of a scene: the same objects in the same order, the same fragments with
// the same depth codes and the same depth and stencil decisions (same coverage), but every
// colour in real arithmetic: each fragment's material evaluated exactly from exactly
// filtered texels and the exactly interpolated vertex colour, clamped once, then blended
// exactly over the real-valued colour buffer. What the 8-bit render differs from it by is
// the precision the scene lost (scene/render.hpp draws it; runtime::measure_error compares).
// An alpha test decides on the exact alpha, so a fragment near its reference may go the
// other way than in the pipeline: that difference is error too.

#include "runtime/image.hpp"
#include "scene/prepare.hpp"

namespace passplan::scene {

runtime::ImageF render_exact(const PreparedScene& scene);

} // namespace passplan::scene
