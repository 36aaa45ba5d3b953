#pragma once
// The abstract syntax tree of a passplan program, as the compiler walks it.
//
// An expression is a std::variant of node types; binary operators are binary nodes (a chain
// `A + B + C` is left-nested), juxtaposition is already a multiplication, and every name is
// resolved to a texture or a `let` binding. parse_program (grammar/parse.hpp) builds it and
// has checked it: names are defined before use, calls have the right argument count,
// swizzles exist, the output is given once. Every node carries its place in the source.

#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace passplan::ast {

// Where a node was written: byte offset into the source and length in bytes.
struct Span {
    std::size_t offset = 0;
    std::size_t length = 0;
};

// A heap-allocated node with value semantics (copies copy the subtree), so recursive
// variants stay plain values.
template <typename Node>
class Box {
public:
    Box(Node node) : node_(std::make_unique<Node>(std::move(node))) {}
    Box(const Box& other) : node_(std::make_unique<Node>(*other.node_)) {}
    Box(Box&&) noexcept = default;
    Box& operator=(const Box& other) {
        if (this != &other) node_ = std::make_unique<Node>(*other.node_);
        return *this;
    }
    Box& operator=(Box&&) noexcept = default;

    Node& operator*() { return *node_; }
    const Node& operator*() const { return *node_; }
    Node* operator->() { return node_.get(); }
    const Node* operator->() const { return node_.get(); }

private:
    std::unique_ptr<Node> node_;
};

// A non-negative numeric constant, e.g. `0.5` or `2`; the same value in every channel.
struct Number {
    double value = 0;
    Span span;
};

// How a colour constant was written; it decides how it prints.
enum class ColorNotation { rgb, rgba, hex6, hex8 };

// A colour constant: `rgb(1, 0.5, 0)` (alpha 1), `rgba(...)`, `#ff8000` (alpha 1) or
// `#ff800080`. Components are in [0, 1]; hex digits k mean k/255.
struct Color {
    std::array<double, 4> rgba{0, 0, 0, 1};
    ColorNotation notation = ColorNotation::rgb;
    Span span;
};

// `color`: the primary (vertex) colour, interpolated across the primitive.
struct VertexColor {
    Span span;
};

enum class NameKind {
    texture, // a texture: a capital letter with optional digits (`A`, `T0`), or declared
    binding, // a `let` binding: its value is the expression of that `let`
};

// A use of a name.
struct Name {
    std::string text;
    NameKind kind = NameKind::texture;
    Span span;
};

struct Negate;
struct Binary;
struct Call;
struct Swizzle;

using Expression = std::variant<Number, Color, VertexColor, Name, Box<Negate>, Box<Binary>,
                                Box<Call>, Box<Swizzle>>;

// `-x`: the negation of every channel (meaningful inside a larger expression, e.g. `B - -A`).
struct Negate {
    Expression operand;
    Span span;
};

enum class BinaryOperator {
    add,      // `a + b`
    subtract, // `a - b`
    multiply, // `a * b` and juxtaposition `ab`, channel by channel
};

struct Binary {
    BinaryOperator op = BinaryOperator::add;
    Expression left;
    Expression right;
    Span span;
};

enum class Function {
    lerp, // lerp(a, b, t) = a·(1 − t) + b·t, channel by channel
    dot3, // dot3(a, b) = 4·Σ_{r,g,b} (a − ½)(b − ½), the same value in all four channels
    min,  // min(a, b), channel by channel
    max,  // max(a, b), channel by channel
};

struct Call {
    Function function = Function::lerp;
    std::vector<Expression> arguments;
    Span span;
};

// `x.rgb`, `x.a`, ... : the letters as written (1, 3 or 4 of r, g, b, a).
// See channels() for which input channel feeds each output channel.
struct Swizzle {
    Expression operand;
    std::string pattern;
    Span span;

    // For each output channel r, g, b, a, the input channel (0 = r ... 3 = a) it takes:
    // one letter fills all four channels, three letters set r, g, b and keep alpha,
    // four letters are exact.
    std::array<int, 4> channels() const;
};

// `texture diffuse, lightmap;` declares long texture names.
struct TextureDeclaration {
    std::vector<Name> names;
    Span span;
};

// `let name = value;`
struct Let {
    Name name;
    Expression value;
    Span span;
};

enum class OutputChannels {
    rgba,  // `out = ...;` or a bare expression
    rgb,   // `out.rgb = ...;`
    alpha, // `out.a = ...;`
};

// The output of the program, or one half of it. Channels that no output statement writes
// are 0 for rgb and 1 for alpha (see output_of).
struct Output {
    OutputChannels channels = OutputChannels::rgba;
    Expression value;
    bool bare = false; // written as a bare expression rather than `out = ...;`
    Span span;
};

using Statement = std::variant<TextureDeclaration, Let, Output>;

struct Program {
    std::vector<Statement> statements;
};

// The expressions that give the output colour: the rgb channels of `rgb` and the alpha
// channel of `alpha` (the same expression for `out = ...`). A missing half is a constant:
// rgb(0, 0, 0) for the colour, 1 for alpha. Bindings stay names; look them up with
// find_binding.
struct ProgramOutput {
    Expression rgb;
    Expression alpha;
};
ProgramOutput output_of(const Program& program);

// The `let` that defines `name`, or nullptr.
const Let* find_binding(const Program& program, std::string_view name);

// Equality of structure and values, ignoring source positions.
bool structurally_equal(const Expression& a, const Expression& b);
bool structurally_equal(const Statement& a, const Statement& b);
bool structurally_equal(const Program& a, const Program& b);

// The span of any expression node.
Span span_of(const Expression& expression);

// Spellings used by the printer, the JSON writer and diagnostics.
std::string_view operator_symbol(BinaryOperator op); // "+", "-", "*"
std::string_view function_name(Function function);   // "lerp", ...
int argument_count(Function function);

} // namespace passplan::ast
