#pragma once
// TakeBuffer<T>: dds_take into storage owned by the buffer, reused on every take, so the control path
// allocates nothing per sample (Reader<T>::take_counting builds three vectors per call). T is a flat
// idlc struct (no pointers), which Cyclone deserialises straight into caller memory.
#include <dds/dds.h>

#include <array>
#include <cstddef>
#include <cstdint>

#include "dds/topic.hpp"

namespace dive::autopilot {

template <dds::FlatSample T, std::size_t kBatch = 32>
class TakeBuffer {
 public:
  TakeBuffer() noexcept {
    for (std::size_t i = 0; i < kBatch; ++i) ptrs_[i] = &data_[i];
  }
  TakeBuffer(const TakeBuffer&) = delete;  // ptrs_ point into this object
  TakeBuffer& operator=(const TakeBuffer&) = delete;

  // Takes everything `reader` holds, kBatch at a time (the reader's history depth bounds the loop),
  // and calls on_sample(const T&, const dds_sample_info_t&) for each valid sample, oldest first per
  // instance (the info names its writer and instance, what seq progress is kept by). Returns the
  // number taken, or dds_take's negative code (the samples of earlier batches were delivered).
  template <typename OnSample>
  dds_return_t take_each(dds_entity_t reader, OnSample&& on_sample) {
    dds_return_t total = 0;
    while (true) {
      const dds_return_t n = dds_take(reader, ptrs_.data(), infos_.data(), kBatch, static_cast<std::uint32_t>(kBatch));
      if (n < 0) return n;
      for (dds_return_t i = 0; i < n; ++i)
        if (const auto& info = infos_[static_cast<std::size_t>(i)]; info.valid_data)
          on_sample(data_[static_cast<std::size_t>(i)], info);
      total += n;
      if (static_cast<std::size_t>(n) < kBatch) return total;
    }
  }

 private:
  std::array<T, kBatch> data_{};
  std::array<void*, kBatch> ptrs_{};
  std::array<dds_sample_info_t, kBatch> infos_{};
};

}  // namespace dive::autopilot
