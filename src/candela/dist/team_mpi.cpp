// ProcessTeam over MPI_COMM_WORLD (Open MPI from Debian's libopenmpi-dev, or a cluster's MPI).
#include <mpi.h>

#include <chrono>
#include <climits>
#include <cstdlib>
#include <deque>
#include <string>

#include "candela/core/error.h"
#include "candela/dist/team.h"

namespace candela::dist {

namespace {

// Adds the time of its scope to a counter: every MPI call of the team is timed.
class Timed {
public:
    explicit Timed(double* total) : total_(total), t0_(std::chrono::steady_clock::now()) {}
    ~Timed() {
        *total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    }

private:
    double* total_;
    std::chrono::steady_clock::time_point t0_;
};

void check(int code, const char* call) {
    if (code == MPI_SUCCESS) return;
    char text[MPI_MAX_ERROR_STRING];
    int n = 0;
    MPI_Error_string(code, text, &n);
    throw Error(std::string("MPI: ") + call + " failed: " + std::string(text, size_t(n)));
}

// Byte counts travel as MPI ints; a larger message is refused rather than truncated.
int count_of(size_t bytes) {
    if (bytes > size_t(INT_MAX))
        throw Error("MPI: a message of " + std::to_string(bytes) + " bytes is over 2 GiB");
    return int(bytes);
}

class MpiTeam final : public ProcessTeam {
public:
    MpiTeam() {
        MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
        MPI_Comm_size(MPI_COMM_WORLD, &size_);
        // Errors come back as codes (check() turns them into candela::Error) instead of the
        // default handler's abort without a message of ours.
        MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
    }
    ~MpiTeam() override {
        finish_sends();
        MPI_Finalize();
    }

    int rank() const override { return rank_; }
    int size() const override { return size_; }
    double mpi_seconds() const override { return seconds_; }

    void max_all(std::vector<int64_t>& values) override {
        Timed t(&seconds_);
        check(MPI_Allreduce(MPI_IN_PLACE, values.data(), int(values.size()), MPI_INT64_T, MPI_MAX,
                            MPI_COMM_WORLD),
              "MPI_Allreduce");
    }

    std::vector<std::vector<uint8_t>> all_gather(const std::vector<uint8_t>& mine) override {
        Timed t(&seconds_);
        std::vector<int> counts(static_cast<size_t>(size_)), offsets(static_cast<size_t>(size_));
        const int n = count_of(mine.size());
        check(MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD),
              "MPI_Allgather");
        return split(counts, offsets, [&](uint8_t* all) {
            check(MPI_Allgatherv(mine.data(), n, MPI_BYTE, all, counts.data(), offsets.data(),
                                 MPI_BYTE, MPI_COMM_WORLD),
                  "MPI_Allgatherv");
        });
    }

    std::vector<std::vector<uint8_t>> gather(const std::vector<uint8_t>& mine) override {
        Timed t(&seconds_);
        std::vector<int> counts(static_cast<size_t>(size_)), offsets(static_cast<size_t>(size_));
        const int n = count_of(mine.size());
        check(MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD),
              "MPI_Gather");
        if (rank_ != 0) {
            check(MPI_Gatherv(mine.data(), n, MPI_BYTE, nullptr, nullptr, nullptr, MPI_BYTE, 0,
                              MPI_COMM_WORLD),
                  "MPI_Gatherv");
            return {};
        }
        return split(counts, offsets, [&](uint8_t* all) {
            check(MPI_Gatherv(mine.data(), n, MPI_BYTE, all, counts.data(), offsets.data(),
                              MPI_BYTE, 0, MPI_COMM_WORLD),
                  "MPI_Gatherv");
        });
    }

    void send(int to, std::vector<uint8_t> bytes) override {
        Timed t(&seconds_);
        Pending& p = pending_.emplace_back();
        p.size = int64_t(bytes.size());
        p.bytes = std::move(bytes);
        check(MPI_Isend(&p.size, 1, MPI_INT64_T, to, kSizeTag, MPI_COMM_WORLD, &p.requests[0]),
              "MPI_Isend");
        check(MPI_Isend(p.bytes.data(), count_of(p.bytes.size()), MPI_BYTE, to, kBytesTag,
                        MPI_COMM_WORLD, &p.requests[1]),
              "MPI_Isend");
    }

    std::vector<uint8_t> receive(int from) override {
        Timed t(&seconds_);
        int64_t n = 0;
        check(MPI_Recv(&n, 1, MPI_INT64_T, from, kSizeTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
              "MPI_Recv");
        std::vector<uint8_t> bytes(static_cast<size_t>(n));
        check(MPI_Recv(bytes.data(), count_of(bytes.size()), MPI_BYTE, from, kBytesTag,
                       MPI_COMM_WORLD, MPI_STATUS_IGNORE),
              "MPI_Recv");
        return bytes;
    }

    void finish_sends() override {
        Timed t(&seconds_);
        for (Pending& p : pending_) MPI_Waitall(2, p.requests, MPI_STATUSES_IGNORE);
        pending_.clear();
    }

    [[noreturn]] void abort(int code) override {
        MPI_Abort(MPI_COMM_WORLD, code);
        std::_Exit(code);  // MPI_Abort does not return; in case it does
    }

private:
    static constexpr int kSizeTag = 1, kBytesTag = 2;
    struct Pending {
        int64_t size = 0;
        std::vector<uint8_t> bytes;
        MPI_Request requests[2];
    };

    // Receives into one buffer by `counts`, then cuts it into one vector per rank.
    template <class Receive>
    std::vector<std::vector<uint8_t>> split(const std::vector<int>& counts,
                                            std::vector<int>& offsets, const Receive& receive) {
        size_t total = 0;
        for (size_t r = 0; r < counts.size(); ++r) {
            offsets[r] = count_of(total);
            total += size_t(counts[r]);
        }
        count_of(total);
        std::vector<uint8_t> all(total);
        receive(all.data());
        std::vector<std::vector<uint8_t>> parts(counts.size());
        for (size_t r = 0; r < counts.size(); ++r)
            parts[r].assign(all.begin() + offsets[r], all.begin() + offsets[r] + counts[r]);
        return parts;
    }

    int rank_ = 0, size_ = 1;
    double seconds_ = 0;
    std::deque<Pending> pending_;  // stable addresses while the sends are in flight
};

}  // namespace

std::unique_ptr<ProcessTeam> join(int* argc, char*** argv) {
    if (!launched_by_mpi()) return nullptr;
    int provided = 0;
    // Only the main thread calls MPI; oneTBB's workers never do.
    check(MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
    return std::make_unique<MpiTeam>();
}

}  // namespace candela::dist
