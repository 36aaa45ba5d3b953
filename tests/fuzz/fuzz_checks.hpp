#pragma once
// What each fuzz target checks on one input, shared by the libFuzzer entry points
// (tests/fuzz/*_fuzzer.cpp) and the regression test that replays saved findings
// (tests/fuzz/regressions_test.cpp), so that both judge an input the same way.
//
// Rejecting an input with a passplan::InputError is an expected result. A check returns a
// finding when an accepted input breaks a round trip or an invariant the library promises;
// any other exception escapes to the caller (libFuzzer then aborts at the throw, the
// regression test fails).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace passplan::fuzz {

// What is wrong with an input, or nothing.
using Finding = std::optional<std::string>;

// grammar::parse_program; an accepted program prints, parses back to the same tree and
// prints the same text again.
Finding check_parse(std::string_view input);

// compiler::compile for the built-in gles11 and gl13; every plan it makes loads back from
// its JSON unchanged and can be emitted as text and C.
Finding check_compile(std::string_view input);

// plan::load_plan; for every plan it accepts load_plan(plan_to_json(p)) == p, and writing
// is a fixed point.
Finding check_plan(std::string_view input);

// compiler::load_target; a target it accepts compiles "AB + CD" (or says it cannot) into a
// plan that round-trips. Targets have no writer, so there is no target round trip.
Finding check_target(std::string_view input);

// scene::parse_scene; a scene it accepts keeps the invariants scene/scene.hpp states.
// Scenes have no writer, so there is no scene round trip.
Finding check_scene(std::string_view input);

// scene::parse_scene, prepare_scene and render_scene on a framebuffer of at most 32×32 (its
// textures at most 64×64): every skip leaves the image's bytes as drawing everything does,
// and two threads draw the bytes one does.
Finding check_render(std::string_view input);

// analysis::parse_bench_suite; a suite it accepts has uniquely named entries whose
// expressions parse. Suites have no writer, so there is no suite round trip.
Finding check_suite(std::string_view input);

// A check by its target name ("parse", "compile", "plan", "target", "scene", "render", "suite").
using Check = Finding (*)(std::string_view input);
struct NamedCheck {
    std::string_view name;
    Check check;
};
const std::vector<NamedCheck>& all_checks();

} // namespace passplan::fuzz
