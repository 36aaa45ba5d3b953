#pragma once
// Boost.Fusion adaptation of the parse tree (syntax.hpp), so Spirit X3 fills the structs
// from the grammar's sequence attributes. Leaf nodes (one text member) are filled by semantic
// actions in parser_def.hpp instead: X3 does not unwrap one-member structs.

#include "grammar/syntax.hpp"

#include <boost/fusion/include/adapt_struct.hpp>

BOOST_FUSION_ADAPT_STRUCT(passplan::grammar::syntax::TextureDeclaration, keyword, names)
BOOST_FUSION_ADAPT_STRUCT(passplan::grammar::syntax::Negation, sign, operand)
BOOST_FUSION_ADAPT_STRUCT(passplan::grammar::syntax::Call, function, arguments)
BOOST_FUSION_ADAPT_STRUCT(passplan::grammar::syntax::Postfix, operand, swizzles)
BOOST_FUSION_ADAPT_STRUCT(passplan::grammar::syntax::Link, op, operand)
BOOST_FUSION_ADAPT_STRUCT(passplan::grammar::syntax::Chain, first, rest)
BOOST_FUSION_ADAPT_STRUCT(passplan::grammar::syntax::Let, name, value)
BOOST_FUSION_ADAPT_STRUCT(passplan::grammar::syntax::Output, target, value)
