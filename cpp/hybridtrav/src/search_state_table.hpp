#pragma once
// Private to the lattice planner: the searched states, in an open-addressing hash table (a search
// touches a few hundred thousand of the rows x cols x headings states, so a dense array would cost
// more to clear than the search itself).
#include <cstdint>
#include <vector>

namespace hybridtrav::detail {

struct SearchNode {
    std::uint32_t key = kEmpty;
    std::uint32_t parent = kEmpty;  ///< key of the state this one was reached from
    double g = 0;                   ///< best cost found from the start
    std::int16_t primitive = -1;    ///< index of the primitive from the parent's heading
    bool closed = false;
    static constexpr std::uint32_t kEmpty = 0xFFFFFFFFu;
};

class SearchStateTable {
public:
    explicit SearchStateTable(std::size_t expected = 1u << 14) {
        std::size_t capacity = 16;
        while (capacity < 2 * expected) capacity *= 2;
        slots_.assign(capacity, SearchNode{});
    }

    /// The node of `key`, created (g = +inf) when absent. Invalidates earlier pointers when it grows.
    SearchNode* find_or_insert(std::uint32_t key) {
        if (2 * (size_ + 1) > slots_.size()) grow();
        SearchNode* node = probe(key);
        if (node->key == SearchNode::kEmpty) {
            node->key = key;
            node->g = 1e300;
            ++size_;
        }
        return node;
    }
    SearchNode* find(std::uint32_t key) {
        SearchNode* node = probe(key);
        return node->key == key ? node : nullptr;
    }
    std::size_t size() const { return size_; }

private:
    SearchNode* probe(std::uint32_t key) {
        const std::size_t mask = slots_.size() - 1;
        std::size_t i = (static_cast<std::uint64_t>(key) * 0x9E3779B97F4A7C15ull >> 32) & mask;
        while (slots_[i].key != SearchNode::kEmpty && slots_[i].key != key) i = (i + 1) & mask;
        return &slots_[i];
    }
    void grow() {
        std::vector<SearchNode> old(slots_.size() * 2);
        old.swap(slots_);
        for (const SearchNode& node : old) {
            if (node.key != SearchNode::kEmpty) *probe(node.key) = node;
        }
    }

    std::vector<SearchNode> slots_;
    std::size_t size_ = 0;
};

}  // namespace hybridtrav::detail
