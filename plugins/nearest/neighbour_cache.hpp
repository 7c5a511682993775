#pragma once
// The neighbours of queries asked before, kept while the memory only grows.
//
// Replay asks for the neighbours of every stored state after every episode
// (its targets use Q at each s'), and between two replays the memory only
// gains the new episode's points at its end. The k nearest points of a query
// asked before are then the k best of its old k nearest and the points
// appended since. Neighbours ranks by (distance, index), so that is exactly
// the answer of a full search, found at the cost of the new points alone:
// replay's queries stop growing dearer with the memory.
//
// Entries not asked for since the memory last changed are dropped at a
// change once they are most of the cache, so it holds at most about twice
// one replay's queries. Replay asks in the same order every time, so the
// entry after the last one found is tried before the hash map: a hit then
// reads the arrays front to back. Thread-safe.
#include <cstdint>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "neighbour_index.hpp"

namespace ebnn::nearest {

class NeighbourCache {
public:
    /// For queries of `dims` values; keeps up to `width` neighbours per
    /// query (asked for more, it searches).
    NeighbourCache(Index dims, Index width) : d_(dims), width_(width) {}

    /// The memory now has `n` points, of which the first `keep` are those
    /// of before, unchanged (0: none are).
    void memory_changed(Index n, Index keep);

    /// What index.search(x, k, out) gives, from the cache where x was
    /// asked before. `index` is the one whose changes this cache was told.
    void search(ConstVectorRef x, Index k, const NeighbourIndex& index, Neighbours& out);

    /// The queries held.
    std::size_t size() const;

private:
    static constexpr std::size_t none = static_cast<std::size_t>(-1);
    /// The entry holding x (its key `key`), or `none`.
    std::size_t find(std::uint64_t key, ConstVectorRef x) const;
    /// The cached neighbours of x into `out` and the memory size they were
    /// found in; false if none are cached, or too few for k. `slot` is x's
    /// entry, or `none`.
    bool recall(std::uint64_t key, ConstVectorRef x, Index k, Neighbours& out, Index& seen, std::size_t& slot);
    /// Stores `found` as x's neighbours in entry `slot` (`none`: x's entry,
    /// added if there is none).
    void remember(std::uint64_t key, ConstVectorRef x, const Neighbours& found, Index seen, std::size_t slot);
    /// Keeps only the entries asked in the last epoch and found in at most
    /// `valid` points, in their order.
    void compact(Index valid);

    // Entries in the order first asked (replay asks in the same order every
    // time, so it reads these arrays front to back): per entry a key, the
    // query (d values, bit for bit), up to width_ (distance^2, index) pairs.
    struct Entry {
        std::uint64_t key;
        Index seen;          ///< the memory size its neighbours were found in
        Index held;          ///< neighbours kept
        std::uint64_t used;  ///< the last epoch it was asked in
    };
    const Index d_, width_;
    mutable std::mutex mutex_;
    std::vector<Entry> entries_;
    std::vector<double> queries_, dist2_;
    std::vector<Index> index_;
    std::unordered_map<std::uint64_t, std::size_t> slot_;  ///< key -> entry
    std::uint64_t epoch_ = 0;                              ///< memory changes so far
    std::size_t asked_ = 0;                                ///< entries asked in this epoch
    std::size_t next_ = 0;                                 ///< the entry after the last one asked
    Index max_seen_ = 0;                                   ///< the largest `seen` of an entry
};

}  // namespace ebnn::nearest
