#pragma once
// <passplan/passplan.hpp>: everything a program needs to compile or load a plan, bind its
// textures, execute it on the exact 8-bit pipeline and read the error it made.
//
// The facade (api/session.hpp, namespace passplan::api) is the one obvious way through;
// the headers below it are the libraries it is built on, for callers who want a stage of
// their own (a listing or C source of a plan, image files, per-step metrics). docs/api.md
// documents the facade with a complete example. Link passplan::api
// (find_package(passplan) then target_link_libraries(... passplan::api)).

#include "api/session.hpp"

// Errors: every bad input is a passplan::InputError.
#include "support/diagnostic.hpp"

// The compiler: targets, compilation, plans and their JSON, text and C forms.
#include "compiler/compile.hpp"
#include "compiler/emit_c.hpp"
#include "compiler/emit_text.hpp"
#include "compiler/plan.hpp"
#include "compiler/plan_json.hpp"
#include "compiler/target.hpp"

// The runtime: bindings, framebuffers, execution, references, metrics, image files.
#include "runtime/binding_spec.hpp"
#include "runtime/executor.hpp"
#include "runtime/framebuffer.hpp"
#include "runtime/image.hpp"
#include "runtime/image_io.hpp"
#include "runtime/metrics.hpp"
#include "runtime/procedural.hpp"
#include "runtime/reference.hpp"
