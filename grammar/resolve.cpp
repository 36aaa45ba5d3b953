#include "grammar/resolve.hpp"

#include "grammar/limits.hpp"
#include "support/diagnostic.hpp"

#include <algorithm>
#include <charconv>
#include <map>
#include <optional>
#include <string>

namespace passplan::grammar {

namespace {

namespace x3 = boost::spirit::x3;
using syntax::Operand;

// An expression and the depth of its tree (a leaf is 1).
struct Built {
    ast::Expression expression;
    int depth = 1;
};

std::optional<ast::Function> function_named(std::string_view name) {
    if (name == "lerp") return ast::Function::lerp;
    if (name == "dot3") return ast::Function::dot3;
    if (name == "min") return ast::Function::min;
    if (name == "max") return ast::Function::max;
    return std::nullopt;
}

bool is_function_name(std::string_view name) {
    return function_named(name) || name == "rgb" || name == "rgba";
}

bool is_texture_letter_name(std::string_view name) {
    return !name.empty() && name[0] >= 'A' && name[0] <= 'Z';
}

bool is_swizzle(std::string_view letters) {
    if (letters.size() != 1 && letters.size() != 3 && letters.size() != 4) return false;
    return letters.find_first_not_of("rgba") == std::string_view::npos;
}

ast::Span span_of(const syntax::Span& node) { return {node.offset, node.length}; }

// The span from the start of `first` to the end of `last`.
ast::Span join(ast::Span first, ast::Span last) {
    return {first.offset, last.offset + last.length - first.offset};
}

// The number an operand is when it is nothing but a number (through the single-element
// chains and swizzle-free postfixes the grammar wraps around every primary).
const syntax::Number* plain_number(const Operand& operand) {
    if (auto* number = boost::get<syntax::Number>(&operand.get())) return number;
    if (auto* chain = boost::get<x3::forward_ast<syntax::Chain>>(&operand.get())) {
        return chain->get().rest.empty() ? plain_number(chain->get().first) : nullptr;
    }
    if (auto* postfix = boost::get<x3::forward_ast<syntax::Postfix>>(&operand.get())) {
        return postfix->get().swizzles.empty() ? plain_number(postfix->get().operand) : nullptr;
    }
    return nullptr;
}

class Resolver {
public:
    Resolver(const syntax::Program& tree, const SourceText& source) : source_(source) {
        // Every definition in the program, to tell "used too early" from "never defined".
        for (const syntax::Statement& statement : tree.statements) {
            if (auto* let = boost::get<syntax::Let>(&statement.get())) {
                later_bindings_.emplace(let->name.text, let->name.offset);
            } else if (auto* textures = boost::get<syntax::TextureDeclaration>(&statement.get())) {
                for (const syntax::Identifier& name : textures->names) {
                    later_textures_.emplace(name.text, name.offset);
                }
            }
        }
    }

    ast::Program run(const syntax::Program& tree) {
        ast::Program program;
        for (const syntax::Statement& statement : tree.statements) {
            program.statements.push_back(boost::apply_visitor(
                [this](const auto& node) { return statement_of(node); }, statement.get()));
        }
        if (!rgb_output_ && !alpha_output_) {
            fail(end_of_last_token(source_.text, source_.text.size()),
                 "the program has no output: write an expression, or 'out = ...;'");
        }
        return program;
    }

    // ---- Statements ----

    ast::Statement statement_of(const syntax::TextureDeclaration& declaration) {
        ast::TextureDeclaration result;
        result.span = span_of(declaration);
        for (const syntax::Identifier& name : declaration.names) {
            define(name);
            textures_.emplace(name.text, name.offset);
            result.names.push_back({name.text, ast::NameKind::texture, span_of(name)});
        }
        return result;
    }

    ast::Statement statement_of(const syntax::Let& let) {
        Built value = build(let.value);
        define(let.name);
        bindings_.emplace(let.name.text, let.name.offset);
        return ast::Let{{let.name.text, ast::NameKind::binding, span_of(let.name)},
                        std::move(value.expression),
                        span_of(let)};
    }

    ast::Statement statement_of(const syntax::Output& output) {
        ast::Output result;
        result.bare = output.target.empty();
        result.span = span_of(output);
        if (output.target == "out.rgb") {
            result.channels = ast::OutputChannels::rgb;
        } else if (output.target == "out.a") {
            result.channels = ast::OutputChannels::alpha;
        } else if (!result.bare && output.target != "out" && output.target != "out.rgba") {
            fail(output.offset,
                 "'" + output.target + "' does not exist: write 'out', 'out.rgb' or 'out.a'",
                 output.target.size());
        }
        bool sets_rgb = result.channels != ast::OutputChannels::alpha;
        bool sets_alpha = result.channels != ast::OutputChannels::rgb;
        std::optional<std::size_t> earlier;
        if (sets_rgb && rgb_output_) earlier = rgb_output_;
        if (sets_alpha && alpha_output_) earlier = alpha_output_;
        if (earlier) fail(output.offset, "output given twice (first at " + place(*earlier) + ")");
        if (sets_rgb) rgb_output_ = output.offset;
        if (sets_alpha) alpha_output_ = output.offset;
        result.value = build(output.value).expression;
        return result;
    }

    // ---- Expressions ----

    Built build(const Operand& operand) {
        return boost::apply_visitor([this](const auto& node) { return build_node(node); },
                                    operand.get());
    }

    template <typename Node>
    Built build_node(const x3::forward_ast<Node>& node) {
        return build_node(node.get());
    }

    Built build_node(const syntax::Number& number) {
        double value = 0;
        const char* end = number.text.data() + number.text.size();
        auto [stop, error] = std::from_chars(number.text.data(), end, value);
        if (error != std::errc() || stop != end) {
            fail(number.offset, "number '" + number.text + "' is out of range", number.length);
        }
        return {ast::Number{value, span_of(number)}};
    }

    Built build_node(const syntax::HexColor& hex) {
        ast::Color color;
        color.notation =
            hex.digits.size() == 8 ? ast::ColorNotation::hex8 : ast::ColorNotation::hex6;
        for (std::size_t i = 0; i * 2 < hex.digits.size(); ++i) {
            color.rgba[i] = std::stoi(hex.digits.substr(i * 2, 2), nullptr, 16) / 255.0;
        }
        color.span = span_of(hex);
        return {color};
    }

    Built build_node(const syntax::Identifier& identifier) {
        if (identifier.text == "color") return {ast::VertexColor{span_of(identifier)}};
        return {ast::Name{identifier.text, kind_of(identifier), span_of(identifier)}};
    }

    Built build_node(const syntax::Negation& negation) {
        Built operand = build(negation.operand);
        return deeper(
            ast::Box<ast::Negate>(ast::Negate{std::move(operand.expression), span_of(negation)}),
            operand.depth + 1, negation.offset);
    }

    Built build_node(const syntax::Postfix& postfix) {
        Built result = build(postfix.operand);
        for (const syntax::Swizzle& swizzle : postfix.swizzles) {
            if (!is_swizzle(swizzle.letters)) {
                fail(swizzle.offset,
                     "swizzle '." + swizzle.letters +
                         "' does not exist: write 1, 3 or 4 of the letters r, g, b, a "
                         "(as in .a, .rgb, .bgra)",
                     swizzle.length);
            }
            ast::Span span = join(span_of(postfix), span_of(swizzle));
            result = deeper(ast::Box<ast::Swizzle>(
                                ast::Swizzle{std::move(result.expression), swizzle.letters, span}),
                            result.depth + 1, swizzle.offset);
        }
        return result;
    }

    Built build_node(const syntax::Chain& chain) {
        Built result = build(chain.first);
        for (const syntax::Link& link : chain.rest) {
            Built right = build(link.operand);
            ast::BinaryOperator op = link.op == '+'   ? ast::BinaryOperator::add
                                     : link.op == '-' ? ast::BinaryOperator::subtract
                                                      : ast::BinaryOperator::multiply;
            ast::Span span = join(ast::span_of(result.expression), ast::span_of(right.expression));
            int depth = std::max(result.depth, right.depth) + 1;
            result = deeper(ast::Box<ast::Binary>(ast::Binary{op, std::move(result.expression),
                                                              std::move(right.expression), span}),
                            depth, link.offset);
        }
        return result;
    }

    Built build_node(const syntax::Call& call) {
        const std::string& name = call.function.text;
        if (name == "rgb" || name == "rgba") return color_constant(call);
        std::optional<ast::Function> function = function_named(name);
        if (!function) return product_or_unknown(call);
        check_argument_count(call, std::size_t(ast::argument_count(*function)));
        ast::Call result{*function, {}, span_of(call)};
        int depth = 0;
        for (const Operand& argument : call.arguments) {
            Built built = build(argument);
            depth = std::max(depth, built.depth);
            result.arguments.push_back(std::move(built.expression));
        }
        return deeper(ast::Box<ast::Call>(std::move(result)), depth + 1, call.offset);
    }

private:
    // `rgb(r, g, b)` and `rgba(r, g, b, a)`: numbers from 0 to 1.
    Built color_constant(const syntax::Call& call) {
        bool with_alpha = call.function.text == "rgba";
        check_argument_count(call, with_alpha ? 4 : 3);
        ast::Color color;
        color.notation = with_alpha ? ast::ColorNotation::rgba : ast::ColorNotation::rgb;
        for (std::size_t i = 0; i < call.arguments.size(); ++i) {
            const syntax::Number* number = plain_number(call.arguments[i]);
            double value = -1;
            if (number) value = std::get<ast::Number>(build_node(*number).expression).value;
            if (value < 0 || value > 1) {
                std::size_t at = next_token(source_.text, syntax_offset(call.arguments[i]));
                fail(at, "a colour component is a number from 0 to 1");
            }
            color.rgba[i] = value;
        }
        color.span = span_of(call);
        return {color};
    }

    // `diffuse(B + C)` multiplies a defined name by a bracketed factor, as `A(B + C)` does;
    // any other `name(...)` is a call of a function that does not exist.
    Built product_or_unknown(const syntax::Call& call) {
        const syntax::Identifier& name = call.function;
        if (defined(name.text) && call.arguments.size() == 1) {
            Built right = build(call.arguments[0]);
            ast::Name left{name.text, kind_of(name), span_of(name)};
            return deeper(
                ast::Box<ast::Binary>(ast::Binary{ast::BinaryOperator::multiply, left,
                                                  std::move(right.expression), span_of(call)}),
                right.depth + 1, call.offset);
        }
        if (defined(name.text)) {
            fail(name.offset,
                 "'" + name.text + "' is not a function; write '" + name.text +
                     " * (...)' to multiply",
                 name.length);
        }
        // A name defined further down: say so rather than "unknown function".
        if (later_bindings_.count(name.text) || later_textures_.count(name.text)) kind_of(name);
        fail(name.offset,
             "unknown function '" + name.text +
                 "' (the functions are lerp, dot3, min, max, rgb, rgba)",
             name.length);
    }

    void check_argument_count(const syntax::Call& call, std::size_t expected) {
        if (call.arguments.size() == expected) return;
        fail(call.function.offset,
             "'" + call.function.text + "' takes " + std::to_string(expected) + " arguments, not " +
                 std::to_string(call.arguments.size()),
             call.function.length);
    }

    // What a name used in an expression refers to, or the error why it refers to nothing.
    ast::NameKind kind_of(const syntax::Identifier& name) {
        if (is_texture_letter_name(name.text) || textures_.count(name.text))
            return ast::NameKind::texture;
        if (bindings_.count(name.text)) return ast::NameKind::binding;
        if (later_bindings_.count(name.text)) {
            fail(name.offset,
                 "'" + name.text + "' is used before its 'let' (at " +
                     place(later_bindings_.at(name.text)) + ")",
                 name.length);
        }
        if (later_textures_.count(name.text)) {
            fail(name.offset,
                 "'" + name.text + "' is used before its texture declaration (at " +
                     place(later_textures_.at(name.text)) + ")",
                 name.length);
        }
        if (is_function_name(name.text)) {
            fail(name.offset,
                 "'" + name.text + "' is a function and needs its arguments, as in '" + name.text +
                     "(...)'",
                 name.length);
        }
        if (name.text == fog_coordinate_name) fail_reserved(name);
        fail(name.offset,
             "undeclared name '" + name.text + "': declare a texture with 'texture " + name.text +
                 ";' or bind it with 'let " + name.text + " = ...;'",
             name.length);
    }

    bool defined(const std::string& name) const {
        return textures_.count(name) || bindings_.count(name);
    }

    // A new texture or binding name: not a function, not defined before.
    void define(const syntax::Identifier& name) {
        if (is_function_name(name.text)) {
            fail(name.offset, "'" + name.text + "' is the name of a function", name.length);
        }
        if (name.text == fog_coordinate_name) fail_reserved(name);
        std::optional<std::size_t> earlier;
        if (auto texture = textures_.find(name.text); texture != textures_.end())
            earlier = texture->second;
        if (auto binding = bindings_.find(name.text); binding != bindings_.end())
            earlier = binding->second;
        if (earlier) {
            fail(name.offset, "'" + name.text + "' is already defined (at " + place(*earlier) + ")",
                 name.length);
        }
    }

    // The fog coordinate is bound by that name beside the textures (--bind fog_coordinate=…),
    // so no texture or binding of the program may take it.
    static constexpr std::string_view fog_coordinate_name = "fog_coordinate";
    [[noreturn]] void fail_reserved(const syntax::Identifier& name) const {
        fail(name.offset,
             "'fog_coordinate' is reserved for the fog's eye distance (bound with --bind fog_coordinate=...); "
             "choose another name",
             name.length);
    }

    Built deeper(ast::Expression expression, int depth, std::size_t offset) {
        if (depth > max_nesting_depth) throw_nesting_error(source_, offset);
        return {std::move(expression), depth};
    }

    std::size_t syntax_offset(const Operand& operand) {
        return boost::apply_visitor(
            [](const auto& node) -> std::size_t {
                if constexpr (std::is_base_of_v<syntax::Span, std::decay_t<decltype(node)>>) {
                    return node.offset;
                } else {
                    return node.get().offset;
                }
            },
            operand.get());
    }

    std::string place(std::size_t offset) const {
        SourceLocation location = locate(source_.text, offset);
        return std::to_string(location.line) + ":" + std::to_string(location.column);
    }

    [[noreturn]] void fail(std::size_t offset, std::string message, std::size_t length = 1) const {
        throw InputError(make_diagnostic(std::string(source_.where), source_.text,
                                         locate(source_.text, offset, length), std::move(message)));
    }

    const SourceText& source_;
    std::map<std::string, std::size_t, std::less<>> textures_;       // declared so far
    std::map<std::string, std::size_t, std::less<>> bindings_;       // bound so far
    std::map<std::string, std::size_t, std::less<>> later_textures_; // anywhere in the program
    std::map<std::string, std::size_t, std::less<>> later_bindings_;
    std::optional<std::size_t> rgb_output_; // offset of the statement that set it
    std::optional<std::size_t> alpha_output_;
};

} // namespace

ast::Program resolve(const syntax::Program& tree, const SourceText& source) {
    return Resolver(tree, source).run(tree);
}

} // namespace passplan::grammar
