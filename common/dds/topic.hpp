// Topic<T>: a named topic of IDL-generated type T.
#pragma once

#include "dds/entity.hpp"
#include "dds/error.hpp"
#include "dds/participant.hpp"
#include "dds/qos.hpp"

#include <string>
#include <type_traits>
#include <utility>

namespace dive::dds {

// Maps a generated type to its descriptor; specialised for the dive types in dive_topics.hpp:
//   template <> struct TopicTraits<dive_X> {
//     static const dds_topic_descriptor_t& descriptor() noexcept { return dive_X_desc; } };
template <typename T>
struct TopicTraits;

// Samples are copied by value into and out of DDS, so T must be flat: bounded strings
// (char[N+1]) and arrays only, no `char*`/sequence members whose memory DDS would own.
template <typename T>
concept FlatSample = std::is_trivially_copyable_v<T> && std::is_standard_layout_v<T>;

template <FlatSample T>
class Topic : public Entity {
 public:
  Topic(const Participant& participant, std::string name, const QosProfile& profile,
        const dds_topic_descriptor_t& descriptor = TopicTraits<T>::descriptor())
      : Entity(create(participant, name, profile, descriptor)), name_(std::move(name)) {}

  [[nodiscard]] const std::string& name() const noexcept { return name_; }

 private:
  static dds_entity_t create(const Participant& participant, const std::string& name,
                             const QosProfile& profile, const dds_topic_descriptor_t& descriptor) {
    const QosPtr qos = make_qos(profile);
    return check(dds_create_topic(participant.handle(), &descriptor, name.c_str(), qos.get(), nullptr),
                 "dds_create_topic", name);
  }

  std::string name_;
};

}  // namespace dive::dds
