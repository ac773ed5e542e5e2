// The processes one render is spread over (dist/: MPI ranks), seen from a method: its rank, how
// many there are, and the few collective exchanges the methods need to split view-independent
// work by index ranges (photons, patches) and put the parts back together in index order. A
// render in one process has no team (Settings::team is null) and every method does all of its
// work itself. Every call but rank() and size() is collective: each rank makes it, in the same
// order.
#pragma once

#include <cstdint>
#include <vector>

namespace candela::render {

class Team {
public:
    virtual ~Team() = default;
    virtual int rank() const = 0;
    virtual int size() const = 0;

    // Each rank's values replaced by their maximum over the ranks, element by element.
    virtual void max_all(std::vector<int64_t>& values) = 0;
    // Every rank gets every rank's bytes, in rank order.
    virtual std::vector<std::vector<uint8_t>> all_gather(const std::vector<uint8_t>& mine) = 0;
    // Rank 0 gets every rank's bytes in rank order; the other ranks get nothing.
    virtual std::vector<std::vector<uint8_t>> gather(const std::vector<uint8_t>& mine) = 0;
    // Point to point, in order per pair of ranks: send returns at once (the bytes are kept until
    // finish_sends, which waits until every one was received).
    virtual void send(int to, std::vector<uint8_t> bytes) = 0;
    virtual std::vector<uint8_t> receive(int from) = 0;
    virtual void finish_sends() = 0;
};

// [begin, end) of `count` items for rank `rank` of `ranks`: contiguous, in rank order, sizes
// differing by at most one.
struct IndexRange {
    int64_t begin = 0, end = 0;
};
inline IndexRange share_of(int64_t count, int rank, int ranks) {
    const int64_t r = rank, n = ranks > 0 ? ranks : 1;
    return {count * r / n, count * (r + 1) / n};
}

}  // namespace candela::render
