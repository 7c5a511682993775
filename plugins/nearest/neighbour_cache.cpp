// NeighbourCache (see neighbour_cache.hpp).
#include "neighbour_cache.hpp"

#include <cstring>

namespace ebnn::nearest {
namespace {

/// A hash of x's bits (a collision only costs a search: entries keep x).
std::uint64_t key_of(ConstVectorRef x) {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (Index j = 0; j < x.size(); ++j) {
        std::uint64_t bits;
        std::memcpy(&bits, x.data() + j, sizeof bits);
        h = (h ^ bits) * 0x100000001b3ull;
        h ^= h >> 29;
    }
    return h;
}

bool same_bits(const std::vector<double>& a, ConstVectorRef x) {
    return static_cast<Index>(a.size()) == x.size() && std::memcmp(a.data(), x.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace

void NeighbourCache::memory_changed(Index n, Index keep) {
    std::lock_guard lock(mutex_);
    ++epoch_;
    if (keep == 0 || n < keep) {
        entries_.clear();
        return;
    }
    std::erase_if(entries_, [&](const auto& e) { return e.second.used + 1 < epoch_ || e.second.seen > keep; });
}

std::size_t NeighbourCache::size() const {
    std::lock_guard lock(mutex_);
    return entries_.size();
}

bool NeighbourCache::recall(std::uint64_t key, ConstVectorRef x, Index k, Neighbours& out, Index& seen) {
    std::lock_guard lock(mutex_);
    const auto it = entries_.find(key);
    if (it == entries_.end() || !same_bits(it->second.query, x)) return false;
    Entry& e = it->second;
    const auto held = static_cast<Index>(e.dist2.size());
    // Fewer than k held is enough only if they were all the points there were.
    if (held < k && held != e.seen) return false;
    out.reset(k);
    for (Index i = 0; i < held; ++i) out.offer(e.dist2[static_cast<std::size_t>(i)], e.index[static_cast<std::size_t>(i)]);
    e.used = epoch_;
    seen = e.seen;
    return true;
}

void NeighbourCache::remember(std::uint64_t key, ConstVectorRef x, const Neighbours& found, Index seen) {
    std::lock_guard lock(mutex_);
    Entry& e = entries_[key];
    e.query.assign(x.data(), x.data() + x.size());
    e.dist2.resize(static_cast<std::size_t>(found.size()));
    e.index.resize(e.dist2.size());
    for (Index i = 0; i < found.size(); ++i) {
        e.dist2[static_cast<std::size_t>(i)] = found.dist2(i);
        e.index[static_cast<std::size_t>(i)] = found.index(i);
    }
    e.seen = seen;
    e.used = epoch_;
}

void NeighbourCache::search(ConstVectorRef x, Index k, const NeighbourIndex& index, const Matrix& points,
                            const Vector& inv_scale2, Neighbours& out) {
    if (!x.allFinite()) return index.search(x, k, out);  // NaN ranks by offer order: not worth keeping
    const std::uint64_t key = key_of(x);
    const Index n = points.cols(), d = x.size();
    Index seen = 0;
    if (!recall(key, x, k, out, seen)) {
        index.search(x, k, out);
    } else if (seen == n) {
        return;  // nothing was added since
    } else {
        for (Index i = seen; i < n; ++i) out.offer(scaled_distance2(x.data(), points.col(i).data(), inv_scale2.data(), d), i);
    }
    remember(key, x, out, n);
}

}  // namespace ebnn::nearest
