#pragma once
// Draws a prepared scene through the 8-bit pipeline, skipping what the image does not need
// without changing a byte of it (RenderOptions::skip = false draws everything the naive way;
// tests/scene/render_test.cpp renders every example scene both ways and compares):
//
//   - early depth: a pass without alpha test runs its depth and stencil tests before any
//     texture unit samples or combines (runtime/pass_program.hpp);
//   - tile rejection: the depth buffer keeps each 16×16 tile's depth range, and a triangle
//     whose depth range fails the test against all of a tile is not rasterized there;
//   - constant inputs: a pass whose inputs are all constant becomes one without units, and
//     a later pass that such a constant makes an identity is dropped, and so is a unit that
//     returns its PREVIOUS unchanged or a leading run of constant units (scene/specialize.hpp);
//     a constant texture is never sampled;
//   - buffers: a depth or stencil buffer no pass uses is not allocated nor cleared;
//   - clears: the colour clear is elided when the first object's first pass covers every
//     pixel and writes it; the depth clear too when it also covers every pixel exactly once.
//
// Every skip is counted, for the scene and per object. Bands of rows are drawn in parallel,
// each through every object's passes in order; the bytes and counts are the same for every
// thread count. That holds for copies too: a plan's temporaries, and the scratch buffer a
// composed object is drawn through (scene/composite.hpp), are read at the fragment's own
// pixel, so a band copies its own rows.

#include "runtime/image.hpp"
#include "scene/prepare.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace passplan::scene {

struct RenderOptions {
    bool skip = true;
    int threads = 0; // threads drawing bands of rows (whole 16-row depth tiles); 0: the default
};

struct FragmentCounters {
    std::uint64_t rasterized = 0;       // fragments the rasterizer produced
    std::uint64_t shaded = 0;           // fragments whose texture units and blending ran
    std::uint64_t early_z_rejected = 0; // rejected by early depth/stencil before shading
    std::uint64_t written = 0;          // passed every test and were stored
    std::uint64_t tiles_rejected = 0;   // triangle × tile pairs not rasterized (hidden)

    FragmentCounters& operator+=(const FragmentCounters& other);
};

// Window triangles (after clipping): face culling discards triangles before setup, so a
// culled one costs nothing in any pass.
struct TriangleCounters {
    std::uint64_t drawn = 0;  // what the object's passes draw
    std::uint64_t culled = 0; // discarded by the object's cull state

    TriangleCounters& operator+=(const TriangleCounters& other);
};

struct PassCounters {
    int planned = 0; // passes of the compiled plans
    int run = 0;
    int skipped = 0; // identities dropped
    int folded = 0;  // run without units: every input constant
    int stages_planned = 0; // texture units of the passes planned
    int stages_run = 0;     // texture units of the passes run, after constant units were dropped
    // Copies of a framebuffer to a texture that a later pass reads: the plans' copies to
    // temporaries and each composed group's scratch buffer; each is a synchronisation point.
    int copies = 0;
    int composites = 0; // composite passes: one for each group of a composed object

    PassCounters& operator+=(const PassCounters& other);
};

struct ObjectCounters {
    std::string name;
    TriangleCounters triangles;
    FragmentCounters fragments;
    PassCounters passes;
};

struct RenderCounters {
    TriangleCounters triangles;
    FragmentCounters fragments;
    PassCounters passes;
    std::vector<std::string> buffers_allocated; // "color", "depth", "stencil", "scratch", "temporary t0"
    std::vector<std::string> clears_elided;     // buffers whose clear was elided
    std::uint64_t visible_pixels = 0;           // pixels some fragment was stored into
    std::vector<ObjectCounters> objects;        // in draw order
};

struct RenderResult {
    runtime::Framebuffer framebuffer;
    RenderCounters counters;
};

RenderResult render_scene(const PreparedScene& scene, const RenderOptions& options = {});

} // namespace passplan::scene
