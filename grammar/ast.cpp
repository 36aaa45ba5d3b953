#include "grammar/ast.hpp"

#include <stdexcept>

namespace passplan::ast {

namespace {

int channel_index(char letter) {
    switch (letter) {
    case 'r': return 0;
    case 'g': return 1;
    case 'b': return 2;
    case 'a': return 3;
    }
    throw std::logic_error(std::string("not a channel letter: ") + letter);
}

template <typename Node>
const Node* as(const Expression& expression) {
    return std::get_if<Node>(&expression);
}

template <typename Node>
const Node* as_boxed(const Expression& expression) {
    const Box<Node>* box = std::get_if<Box<Node>>(&expression);
    return box ? &**box : nullptr;
}

bool same_names(const Name& a, const Name& b) { return a.text == b.text && a.kind == b.kind; }

} // namespace

std::array<int, 4> Swizzle::channels() const {
    std::array<int, 4> selection{0, 1, 2, 3};
    if (pattern.size() == 1) {
        selection.fill(channel_index(pattern[0]));
    } else if (pattern.size() == 3 || pattern.size() == 4) {
        for (std::size_t i = 0; i < pattern.size(); ++i) selection[i] = channel_index(pattern[i]);
    } else {
        throw std::logic_error("swizzle '." + pattern + "' does not exist");
    }
    return selection;
}

ProgramOutput output_of(const Program& program) {
    const Output* rgb = nullptr;
    const Output* alpha = nullptr;
    for (const Statement& statement : program.statements) {
        const Output* output = std::get_if<Output>(&statement);
        if (!output) continue;
        if (output->channels != OutputChannels::alpha) rgb = output;
        if (output->channels != OutputChannels::rgb) alpha = output;
    }
    ProgramOutput result{Color{{0, 0, 0, 1}, ColorNotation::rgb, {}}, Number{1, {}}};
    if (rgb) result.rgb = rgb->value;
    if (alpha) result.alpha = alpha->value;
    return result;
}

const Let* find_binding(const Program& program, std::string_view name) {
    for (const Statement& statement : program.statements) {
        const Let* let = std::get_if<Let>(&statement);
        if (let && let->name.text == name) return let;
    }
    return nullptr;
}

bool structurally_equal(const Expression& a, const Expression& b) {
    if (a.index() != b.index()) return false;
    if (const Number* x = as<Number>(a)) return x->value == as<Number>(b)->value;
    if (const Color* x = as<Color>(a)) {
        const Color* y = as<Color>(b);
        return x->rgba == y->rgba && x->notation == y->notation;
    }
    if (as<VertexColor>(a)) return true;
    if (const Name* x = as<Name>(a)) return same_names(*x, *as<Name>(b));
    if (const Negate* x = as_boxed<Negate>(a)) {
        return structurally_equal(x->operand, as_boxed<Negate>(b)->operand);
    }
    if (const Binary* x = as_boxed<Binary>(a)) {
        const Binary* y = as_boxed<Binary>(b);
        return x->op == y->op && structurally_equal(x->left, y->left) &&
               structurally_equal(x->right, y->right);
    }
    if (const Call* x = as_boxed<Call>(a)) {
        const Call* y = as_boxed<Call>(b);
        if (x->function != y->function || x->arguments.size() != y->arguments.size()) return false;
        for (std::size_t i = 0; i < x->arguments.size(); ++i) {
            if (!structurally_equal(x->arguments[i], y->arguments[i])) return false;
        }
        return true;
    }
    const Swizzle* x = as_boxed<Swizzle>(a);
    const Swizzle* y = as_boxed<Swizzle>(b);
    return x->pattern == y->pattern && structurally_equal(x->operand, y->operand);
}

bool structurally_equal(const Statement& a, const Statement& b) {
    if (a.index() != b.index()) return false;
    if (const TextureDeclaration* x = std::get_if<TextureDeclaration>(&a)) {
        const TextureDeclaration& y = std::get<TextureDeclaration>(b);
        if (x->names.size() != y.names.size()) return false;
        for (std::size_t i = 0; i < x->names.size(); ++i) {
            if (!same_names(x->names[i], y.names[i])) return false;
        }
        return true;
    }
    if (const Let* x = std::get_if<Let>(&a)) {
        const Let& y = std::get<Let>(b);
        return same_names(x->name, y.name) && structurally_equal(x->value, y.value);
    }
    const Output& x = std::get<Output>(a);
    const Output& y = std::get<Output>(b);
    return x.channels == y.channels && x.bare == y.bare && structurally_equal(x.value, y.value);
}

bool structurally_equal(const Program& a, const Program& b) {
    if (a.statements.size() != b.statements.size()) return false;
    for (std::size_t i = 0; i < a.statements.size(); ++i) {
        if (!structurally_equal(a.statements[i], b.statements[i])) return false;
    }
    return true;
}

Span span_of(const Expression& expression) {
    return std::visit(
        [](const auto& node) -> Span {
            if constexpr (requires { node.span; }) {
                return node.span;
            } else {
                return node->span;
            }
        },
        expression);
}

std::string_view operator_symbol(BinaryOperator op) {
    switch (op) {
    case BinaryOperator::add: return "+";
    case BinaryOperator::subtract: return "-";
    case BinaryOperator::multiply: return "*";
    }
    return "?";
}

std::string_view function_name(Function function) {
    switch (function) {
    case Function::lerp: return "lerp";
    case Function::dot3: return "dot3";
    case Function::min: return "min";
    case Function::max: return "max";
    }
    return "?";
}

int argument_count(Function function) { return function == Function::lerp ? 3 : 2; }

} // namespace passplan::ast
