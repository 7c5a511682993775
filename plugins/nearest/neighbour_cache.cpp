// NeighbourCache (see neighbour_cache.hpp).
#include "neighbour_cache.hpp"

#include <algorithm>
#include <bit>

namespace ebnn::nearest {
namespace {

/// A hash of x's bits (a collision only costs a search: entries keep x).
std::uint64_t key_of(ConstVectorRef x) {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (Index j = 0; j < x.size(); ++j) {
        h = (h ^ std::bit_cast<std::uint64_t>(x[j])) * 0x100000001b3ull;
        h ^= h >> 29;
    }
    return h;
}

/// a and b hold the same d doubles, bit for bit (inline: a call to memcmp
/// cost a tenth of replay's time for 4 values).
bool same_bits(const double* a, const double* b, std::size_t d) {
    for (std::size_t j = 0; j < d; ++j)
        if (std::bit_cast<std::uint64_t>(a[j]) != std::bit_cast<std::uint64_t>(b[j])) return false;
    return true;
}

}  // namespace

void NeighbourCache::memory_changed(Index n, Index keep) {
    std::lock_guard lock(mutex_);
    const std::size_t asked = asked_;
    ++epoch_;
    asked_ = 0;
    if (keep == 0 || n < keep) {
        compact(0);
        return;
    }
    // Entries found among points that changed go at once; the others once
    // most were not asked for a whole epoch (at least half go then, so each
    // entry is copied a bounded number of times).
    if (max_seen_ > keep || entries_.size() > 2 * asked) compact(keep);
}

void NeighbourCache::compact(Index valid) {
    std::size_t kept = 0;
    max_seen_ = 0;
    slot_.clear();
    const auto d = static_cast<std::size_t>(d_), w = static_cast<std::size_t>(width_);
    for (std::size_t i = 0; i < entries_.size(); ++i) {
        const Entry& e = entries_[i];
        if (valid == 0 || e.seen > valid || e.used + 1 < epoch_) continue;
        if (kept != i) {
            entries_[kept] = e;
            std::copy_n(queries_.begin() + static_cast<std::ptrdiff_t>(i * d), d, queries_.begin() + static_cast<std::ptrdiff_t>(kept * d));
            std::copy_n(dist2_.begin() + static_cast<std::ptrdiff_t>(i * w), w, dist2_.begin() + static_cast<std::ptrdiff_t>(kept * w));
            std::copy_n(index_.begin() + static_cast<std::ptrdiff_t>(i * w), w, index_.begin() + static_cast<std::ptrdiff_t>(kept * w));
        }
        slot_[e.key] = kept;
        max_seen_ = std::max(max_seen_, e.seen);
        ++kept;
    }
    entries_.resize(kept);
    next_ = 0;
    queries_.resize(kept * d);
    dist2_.resize(kept * w);
    index_.resize(kept * w);
}

std::size_t NeighbourCache::size() const {
    std::lock_guard lock(mutex_);
    return entries_.size();
}

std::size_t NeighbourCache::find(std::uint64_t key, ConstVectorRef x) const {
    std::size_t i = next_;
    if (i >= entries_.size() || entries_[i].key != key) {
        const auto it = slot_.find(key);
        if (it == slot_.end()) return none;
        i = it->second;
    }
    const auto d = static_cast<std::size_t>(d_);
    return same_bits(queries_.data() + i * d, x.data(), d) ? i : none;
}

bool NeighbourCache::recall(std::uint64_t key, ConstVectorRef x, Index k, Neighbours& out, Index& seen,
                            std::size_t& slot) {
    std::lock_guard lock(mutex_);
    slot = find(key, x);
    if (slot == none) return false;
    const std::size_t i = slot;
    next_ = i + 1;
    Entry& e = entries_[i];
    // Fewer than k held is enough only if they were all the points there were.
    if (e.held < k && e.held != e.seen) return false;
    const auto w = static_cast<std::size_t>(width_);
    out.reset(k);
    for (std::size_t j = 0; j < static_cast<std::size_t>(e.held); ++j) out.offer(dist2_[i * w + j], index_[i * w + j]);
    if (e.used != epoch_) e.used = epoch_, ++asked_;
    seen = e.seen;
    return true;
}

void NeighbourCache::remember(std::uint64_t key, ConstVectorRef x, const Neighbours& found, Index seen,
                              std::size_t slot) {
    std::lock_guard lock(mutex_);
    const auto d = static_cast<std::size_t>(d_), w = static_cast<std::size_t>(width_);
    std::size_t i = slot;
    if (i == none) {
        const auto [it, added] = slot_.try_emplace(key, entries_.size());
        i = it->second;  // a new entry, or one whose key x shares (replaced)
        if (added) {
            entries_.push_back({key, 0, 0, epoch_ - 1});
            queries_.resize(queries_.size() + d);
            dist2_.resize(dist2_.size() + w);
            index_.resize(index_.size() + w);
        }
        std::copy_n(x.data(), d, queries_.begin() + static_cast<std::ptrdiff_t>(i * d));
        next_ = i + 1;
    }
    Entry& e = entries_[i];
    e.held = found.size();
    for (std::size_t j = 0; j < static_cast<std::size_t>(e.held); ++j) {
        dist2_[i * w + j] = found.dist2(static_cast<Index>(j));
        index_[i * w + j] = found.index(static_cast<Index>(j));
    }
    e.seen = seen;
    if (e.used != epoch_) e.used = epoch_, ++asked_;
    max_seen_ = std::max(max_seen_, seen);
}

void NeighbourCache::search(ConstVectorRef x, Index k, const NeighbourIndex& index, Neighbours& out) {
    // NaN ranks by offer order, and more neighbours than kept need a search.
    if (k > width_ || x.size() != d_ || !x.allFinite()) return index.search(x, k, out);
    const std::uint64_t key = key_of(x);
    const Index n = index.size();
    Index seen = 0;
    // Slots stay valid until the memory changes, which no search overlaps.
    std::size_t slot = none;
    if (!recall(key, x, k, out, seen, slot)) {
        index.search(x, k, out);
    } else if (seen == n) {
        return;  // nothing was added since
    } else {
        index.offer_from(x, seen, out);
    }
    remember(key, x, out, n, slot);
}

}  // namespace ebnn::nearest
