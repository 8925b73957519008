#pragma once
// Lost-sample accounting for one vehicle's samples on one topic, from the writers' own sequence numbers
// (every dive writer numbers its samples of a vehicle 1, 2, 3, ...). Kept per writer (the reader's
// publication handle): a restarted service is a new writer whose sequence starts again, which is not a
// loss. Pure and header-only: no DDS, no clock.
//
//   seq == last + 1   in order
//   seq  > last + 1   a gap: seq - last - 1 samples of this writer never arrived
//   seq <= last       a duplicate (or reordered) sample: counted, not a gap, `last` unchanged
#include <cstdint>
#include <map>

namespace dive::divectl {

struct SequenceCounts {
  std::uint64_t samples = 0;     // every sample observed
  std::uint64_t gaps = 0;        // sequence numbers skipped, summed over writers
  std::uint64_t duplicates = 0;  // samples whose seq was not above the writer's last
  std::uint64_t writers = 0;     // distinct writers (restarts included)
};

class SequenceTally {
 public:
  enum class Verdict { FirstOfWriter, Resumed, InOrder, Gap, Duplicate };

  Verdict observe(std::uint64_t writer, std::uint64_t seq) {
    ++counts_.samples;
    const auto [it, inserted] = writers_.try_emplace(writer, Run{seq, false});
    if (inserted) {
      ++counts_.writers;
      return Verdict::FirstOfWriter;
    }
    Run& run = it->second;
    if (run.resume) {
      run = Run{seq, false};
      return Verdict::Resumed;
    }
    if (seq <= run.last) {
      ++counts_.duplicates;
      return Verdict::Duplicate;
    }
    const std::uint64_t skipped = seq - run.last - 1;
    run.last = seq;
    counts_.gaps += skipped;
    return skipped == 0 ? Verdict::InOrder : Verdict::Gap;
  }

  // The writer's next sample starts a new run, not measured against its last one: on a topic with
  // exclusive ownership a reader is given only the owner's samples (the others are dropped by design),
  // so a writer that regains ownership resumes with a jump that is no loss.
  void restart(std::uint64_t writer) {
    if (const auto it = writers_.find(writer); it != writers_.end()) {
      it->second.resume = true;
      ++restarts_;
    }
  }

  [[nodiscard]] const SequenceCounts& counts() const noexcept { return counts_; }
  // How often restart() found the writer (ownership changes back to a writer seen before).
  [[nodiscard]] std::uint64_t restarts() const noexcept { return restarts_; }

 private:
  struct Run {
    std::uint64_t last;  // the writer's last seq
    bool resume;         // the next sample starts a new run (restart())
  };
  std::map<std::uint64_t, Run> writers_;  // per writer (publication handle): a handful per vehicle
  SequenceCounts counts_;
  std::uint64_t restarts_ = 0;
};

}  // namespace dive::divectl
