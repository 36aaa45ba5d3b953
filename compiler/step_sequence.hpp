#pragma once
// A persistent sequence of schedule steps: appending and concatenating share what they
// extend, so the scheduler's memo keeps one plan per node in constant space instead of a
// copy of every step below it (a 500-term sum held 125,000 step copies).

#include "compiler/schedule_step.hpp"

#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

namespace passplan::compiler {

class StepSequence {
public:
    StepSequence() = default;
    explicit StepSequence(HalfStep step)
        : root_(std::make_shared<const Node>(Node{std::move(step), nullptr, nullptr, 1})) {}

    // a, then b.
    static StepSequence concat(const StepSequence& a, const StepSequence& b) {
        if (!a.root_) return b;
        if (!b.root_) return a;
        return StepSequence(std::make_shared<const Node>(Node{std::nullopt, a.root_, b.root_, a.size() + b.size()}));
    }

    void push_back(HalfStep step) { *this = concat(*this, StepSequence(std::move(step))); }

    std::size_t size() const { return root_ ? root_->size : 0; }
    bool empty() const { return !root_; }

    const HalfStep& back() const {
        const Node* node = root_.get();
        while (!node->leaf) node = node->right.get();
        return *node->leaf;
    }

    // The sequence with its last step replaced: only the nodes down its right edge are new.
    StepSequence with_back(HalfStep step) const { return StepSequence(replace_back(root_, std::move(step))); }

    std::vector<HalfStep> flatten() const {
        std::vector<HalfStep> steps;
        steps.reserve(size());
        std::vector<const Node*> pending;
        if (root_) pending.push_back(root_.get());
        while (!pending.empty()) {
            const Node* node = pending.back();
            pending.pop_back();
            if (node->leaf) {
                steps.push_back(*node->leaf);
                continue;
            }
            pending.push_back(node->right.get());
            pending.push_back(node->left.get());
        }
        return steps;
    }

private:
    // A leaf holds one step; an inner node is its left sequence, then its right.
    struct Node {
        std::optional<HalfStep> leaf;
        std::shared_ptr<const Node> left, right;
        std::size_t size = 0;
    };

    explicit StepSequence(std::shared_ptr<const Node> root) : root_(std::move(root)) {}

    static std::shared_ptr<const Node> replace_back(const std::shared_ptr<const Node>& node, HalfStep step) {
        if (node->leaf) return std::make_shared<const Node>(Node{std::move(step), nullptr, nullptr, 1});
        return std::make_shared<const Node>(Node{std::nullopt, node->left, replace_back(node->right, std::move(step)), node->size});
    }

    std::shared_ptr<const Node> root_;
};

} // namespace passplan::compiler
