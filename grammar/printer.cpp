#include "grammar/printer.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace passplan::grammar {

namespace {

std::string hex_byte(double value) {
    static const char digits[] = "0123456789abcdef";
    int byte = int(std::lround(value * 255));
    return {digits[byte >> 4], digits[byte & 15]};
}

std::string print_color(const ast::Color& color) {
    switch (color.notation) {
    case ast::ColorNotation::hex6:
        return "#" + hex_byte(color.rgba[0]) + hex_byte(color.rgba[1]) + hex_byte(color.rgba[2]);
    case ast::ColorNotation::hex8:
        return "#" + hex_byte(color.rgba[0]) + hex_byte(color.rgba[1]) + hex_byte(color.rgba[2]) +
               hex_byte(color.rgba[3]);
    case ast::ColorNotation::rgb:
        return "rgb(" + format_number(color.rgba[0]) + ", " + format_number(color.rgba[1]) + ", " +
               format_number(color.rgba[2]) + ")";
    case ast::ColorNotation::rgba:
        return "rgba(" + format_number(color.rgba[0]) + ", " + format_number(color.rgba[1]) + ", " +
               format_number(color.rgba[2]) + ", " + format_number(color.rgba[3]) + ")";
    }
    return "";
}

struct ExpressionPrinter {
    std::string operator()(const ast::Number& number) const { return format_number(number.value); }
    std::string operator()(const ast::Color& color) const { return print_color(color); }
    std::string operator()(const ast::VertexColor&) const { return "color"; }
    std::string operator()(const ast::Name& name) const { return name.text; }
    std::string operator()(const ast::Box<ast::Negate>& negate) const {
        return "(-" + print_expression(negate->operand) + ")";
    }
    std::string operator()(const ast::Box<ast::Binary>& binary) const {
        return "(" + print_expression(binary->left) + " " +
               std::string(ast::operator_symbol(binary->op)) + " " +
               print_expression(binary->right) + ")";
    }
    std::string operator()(const ast::Box<ast::Call>& call) const {
        std::string text = std::string(ast::function_name(call->function)) + "(";
        for (std::size_t i = 0; i < call->arguments.size(); ++i) {
            if (i > 0) text += ", ";
            text += print_expression(call->arguments[i]);
        }
        return text + ")";
    }
    std::string operator()(const ast::Box<ast::Swizzle>& swizzle) const {
        return print_expression(swizzle->operand) + "." + swizzle->pattern;
    }
};

std::string_view output_target(ast::OutputChannels channels) {
    switch (channels) {
    case ast::OutputChannels::rgba: return "out";
    case ast::OutputChannels::rgb: return "out.rgb";
    case ast::OutputChannels::alpha: return "out.a";
    }
    return "out";
}

} // namespace

std::string format_number(double value) {
    if (!std::isfinite(value) || value < 0) {
        throw std::invalid_argument("numbers in a program are finite and not negative");
    }
    char buffer[400];
    auto [end, error] =
        std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed);
    if (error != std::errc()) throw std::invalid_argument("number too long to print");
    return std::string(buffer, end);
}

std::string print_expression(const ast::Expression& expression) {
    return std::visit(ExpressionPrinter{}, expression);
}

std::string print_program(const ast::Program& program) {
    std::string text;
    for (std::size_t i = 0; i < program.statements.size(); ++i) {
        const ast::Statement& statement = program.statements[i];
        bool last = i + 1 == program.statements.size();
        if (auto* declaration = std::get_if<ast::TextureDeclaration>(&statement)) {
            text += "texture ";
            for (std::size_t n = 0; n < declaration->names.size(); ++n) {
                text += (n > 0 ? ", " : "") + declaration->names[n].text;
            }
            text += ";\n";
        } else if (auto* let = std::get_if<ast::Let>(&statement)) {
            text += "let " + let->name.text + " = " + print_expression(let->value) + ";\n";
        } else {
            const ast::Output& output = std::get<ast::Output>(statement);
            if (output.bare) {
                text += print_expression(output.value) + (last ? "\n" : ";\n");
            } else {
                text += std::string(output_target(output.channels)) + " = " +
                        print_expression(output.value) + ";\n";
            }
        }
    }
    return text;
}

} // namespace passplan::grammar
