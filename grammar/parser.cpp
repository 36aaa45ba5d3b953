// The one translation unit that instantiates the Spirit X3 grammar.

#include "grammar/parser_def.hpp"

namespace passplan::grammar {

namespace x3 = boost::spirit::x3;

syntax::Program parse_syntax(std::string_view source, std::string_view where) {
    const SourceText text{source, where};
    if (source.size() > max_source_bytes) throw_size_error(text);
    check_characters(text);

    parser::NestingState nesting;
    syntax::Program program;
    const char* first = source.data();
    const char* const last = source.data() + source.size();
    try {
        auto const grammar = x3::with<parser::source_tag>(
            text)[x3::with<parser::nesting_tag>(nesting)[parser::statement_list]];
        // The grammar either matches all of the input or throws: `> eoi` ends it.
        x3::phrase_parse(first, last, grammar, parser::skipper, program.statements);
    } catch (const parser::NestingTooDeep& too_deep) {
        throw_bracket_error(text, std::size_t(too_deep.where - source.data()));
    }
    return program;
}

} // namespace passplan::grammar
