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
// Entries that no query used during a whole memory change are dropped then,
// so the cache holds about two replays' worth of queries. Thread-safe.
#include <cstdint>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "neighbour_index.hpp"

namespace ebnn::nearest {

class NeighbourCache {
public:
    /// The memory now has `n` points, of which the first `keep` are those
    /// of before, unchanged (0: none are).
    void memory_changed(Index n, Index keep);

    /// The min(k, n) nearest columns of `points` to x into `out`, sorted:
    /// what index.search(x, k, out) gives, from the cache where x was asked
    /// before. `points` and `inv_scale2` are those `index` was built on.
    void search(ConstVectorRef x, Index k, const NeighbourIndex& index, const Matrix& points,
                const Vector& inv_scale2, Neighbours& out);

    /// The queries held.
    std::size_t size() const;

private:
    struct Entry {
        std::vector<double> query;  ///< x, bit for bit
        std::vector<double> dist2;  ///< its nearest when `seen` points were stored, sorted
        std::vector<Index> index;
        Index seen = 0;
        std::uint64_t used = 0;  ///< the last epoch it was asked in
    };
    /// The cached neighbours of x into `out` and the memory size they were
    /// found in; false if none are cached, or too few for k.
    bool recall(std::uint64_t key, ConstVectorRef x, Index k, Neighbours& out, Index& seen);
    void remember(std::uint64_t key, ConstVectorRef x, const Neighbours& found, Index seen);

    mutable std::mutex mutex_;
    std::unordered_map<std::uint64_t, Entry> entries_;
    std::uint64_t epoch_ = 0;  ///< memory changes so far
};

}  // namespace ebnn::nearest
