#include "grammar/parse.hpp"

#include "grammar/parse_syntax.hpp"
#include "grammar/resolve.hpp"

namespace passplan::grammar {

ast::Program parse_program(std::string_view source, std::string_view where) {
    syntax::Program tree = parse_syntax(source, where);
    return resolve(tree, SourceText{source, where});
}

} // namespace passplan::grammar
