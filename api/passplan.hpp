#pragma once
// <passplan/passplan.hpp>: everything a program needs to compile or load a plan, bind its
// textures, execute it on the exact 8-bit pipeline and read the error it made.
//
// It includes only the public headers, which sit beside it at the top of include/passplan/
// and are the stable interface: the facade (<passplan/session.hpp>, namespace passplan::api),
// frames run in the background (<passplan/frame_queue.hpp>),
// passplan::InputError (<passplan/diagnostic.hpp>) and the version (<passplan/version.hpp>).
// The libraries it is built on are installed under <passplan/detail/...> for programs that
// want a stage of their own; they may change between any two versions. docs/api.md documents
// the facade with a complete example. Link passplan::api
// (find_package(passplan) then target_link_libraries(... passplan::api)).

#include <passplan/diagnostic.hpp>
#include <passplan/frame_queue.hpp>
#include <passplan/session.hpp>
#include <passplan/version.hpp>
