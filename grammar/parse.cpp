#include "grammar/parse.hpp"

#include "grammar/deep_stack.hpp"
#include "grammar/parse_syntax.hpp"
#include "grammar/resolve.hpp"

#include <algorithm>

namespace passplan::grammar {

namespace {

// Brackets and minuses bound how deep the parser can recurse. With few of them the
// caller's stack is plenty (64 levels take well under 4 MiB even with sanitizers), and
// starting a thread would cost more than the parse.
bool may_nest_deeply(std::string_view source) {
    constexpr std::ptrdiff_t shallow = 64;
    return std::count(source.begin(), source.end(), '(') +
               std::count(source.begin(), source.end(), '-') >
           shallow;
}

} // namespace

ast::Program parse_program(std::string_view source, std::string_view where) {
    ast::Program program;
    auto parse = [&] {
        syntax::Program tree = parse_syntax(source, where);
        program = resolve(tree, SourceText{source, where});
    };
    // Deep input is parsed, resolved and its parse tree destroyed on a deep stack.
    if (may_nest_deeply(source)) {
        run_on_deep_stack(parse);
    } else {
        parse();
    }
    return program;
}

} // namespace passplan::grammar
