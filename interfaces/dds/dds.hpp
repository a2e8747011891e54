// A thin C++ layer over Cyclone DDS's C API: each entity is a move-only owner of its handle,
// deleted in its destructor; a failing call throws DdsError with the call's name and return code.
//
// Typed through TopicTraits<T> (topics.hpp): the generated C type, its descriptor, its topic name
// and its QoS, so a writer and a reader of one topic always use the same QoS.
//
// Real-time use: once the entities exist, Writer<T>::write and Reader<T>::take allocate nothing
// in this layer. take() deserialises into the caller's samples (no loans); a sequence field is
// (re)allocated by Cyclone only when it is longer than the buffer the sample already has, which
// SampleBuffer<T> reserves at the sequence's bound. Cyclone itself allocated nothing on the
// writing thread either, in a process writing to its own reader (tests/unit/test_dds_allocation).
//
// Cyclone's calls are thread-safe; a Reader's take() uses the reader's own storage, so one thread
// takes from one Reader at a time.
#pragma once

#include <dds/dds.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "interfaces/dds/config.hpp"

namespace pinblast::dds {

// A failed Cyclone call: what() is "call: reason (code)".
class DdsError : public std::runtime_error {
 public:
  DdsError(std::string call, dds_return_t code);
  const std::string& call() const { return call_; }
  dds_return_t code() const { return code_; }

 private:
  std::string call_;
  dds_return_t code_;
};

// Returns rc when it is not an error, else throws DdsError(call, rc).
dds_return_t check(dds_return_t rc, const char* call);

// TopicTraits<T> for each generated C type: name, descriptor(), qos(config), reserve(sample).
template <class T>
struct TopicTraits;

// An owned dds_qos_t.
class Qos {
 public:
  Qos();
  dds_qos_t* get() const { return qos_.get(); }

 private:
  struct Deleter {
    void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
  };
  std::unique_ptr<dds_qos_t, Deleter> qos_;
};

// Owns one entity handle. Deleting a parent deletes its children in Cyclone; a child's own
// destructor then finds its handle gone, which is harmless.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  Entity(Entity&& other) noexcept : handle_(std::exchange(other.handle_, 0)) {}
  Entity& operator=(Entity&& other) noexcept;
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  ~Entity() { reset(); }

  dds_entity_t handle() const { return handle_; }
  void reset() noexcept;

 private:
  dds_entity_t handle_ = 0;
};

// A domain participant configured by DdsConfig (validated here: std::invalid_argument names the
// first bad key). With config.loopback or config.cyclone_xml the domain is created from
// domain_xml(config), whatever CYCLONEDDS_URI says; participants of one process on one domain
// share that domain and must ask for the same configuration (std::invalid_argument otherwise).
// With config.security the participant is secured with that identity (QoS properties); the
// secured participants of one process on one domain must hold the same identity
// (std::invalid_argument otherwise: Cyclone 0.10.2 would give them all the first one's
// permissions). An unsecured participant never matches a secured one.
class Participant : public Entity {
 public:
  explicit Participant(const DdsConfig& config);
  Participant(Participant&& other) noexcept;
  Participant& operator=(Participant&& other) noexcept;
  ~Participant();

  const DdsConfig& config() const { return config_; }
  // Asserts the liveliness of every manual-by-participant writer of this participant (a write
  // does it for all of them too): call it at least once per controller_lease_ns when idle.
  void assert_liveliness() const;

 private:
  void release() noexcept;
  DdsConfig config_;
  bool owns_domain_ref_ = false;
  bool owns_identity_ = false;
};

// Writer and reader QoS of a topic, with the participant's partition.
Qos endpoint_qos(const Participant& participant, const Qos& topic_qos);

template <class T>
class Topic : public Entity {
 public:
  explicit Topic(const Participant& participant)
      : Entity(check(dds_create_topic(participant.handle(), &TopicTraits<T>::descriptor(),
                                      TopicTraits<T>::name,
                                      TopicTraits<T>::qos(participant.config()).get(), nullptr),
                     "dds_create_topic")) {}
};

template <class T>
class Writer : public Entity {
 public:
  Writer(const Participant& participant, const Topic<T>& topic)
      : Entity(check(dds_create_writer(
                         participant.handle(), topic.handle(),
                         endpoint_qos(participant, TopicTraits<T>::qos(participant.config())).get(),
                         nullptr),
                     "dds_create_writer")) {}

  // Queues the sample for every matched reader; never waits on a slow reader (keep-last history,
  // zero blocking time). false: Cyclone refused to queue it now (DDS_RETCODE_TIMEOUT).
  bool write(const T& sample) const {
    const dds_return_t rc = dds_write(handle(), &sample);
    if (rc == DDS_RETCODE_TIMEOUT) return false;
    check(rc, "dds_write");
    return true;
  }
  // Readers matched now (discovery is asynchronous: a remote reader appears some ms later).
  std::uint32_t matched_readers() const {
    dds_publication_matched_status_t s;
    check(dds_get_publication_matched_status(handle(), &s), "dds_get_publication_matched_status");
    return s.current_count;
  }
};

// Polled reader statuses; the *_change fields count since the previous poll.
struct DeadlineStatus {
  std::uint32_t total_count = 0;
  std::int32_t total_count_change = 0;
};
struct LivelinessStatus {
  std::uint32_t alive_count = 0;      // matched writers now alive
  std::uint32_t not_alive_count = 0;  // matched writers whose liveliness is lost
  std::int32_t alive_count_change = 0;
  std::int32_t not_alive_count_change = 0;
};

// The reader statuses that wake a waitset the reader is attached to (its data wakes it through
// data_condition()). Polling a status resets it.
inline constexpr std::uint32_t reader_status_mask =
    DDS_REQUESTED_DEADLINE_MISSED_STATUS | DDS_LIVELINESS_CHANGED_STATUS;

DeadlineStatus poll_deadline_missed(dds_entity_t reader);
LivelinessStatus poll_liveliness(dds_entity_t reader);
std::uint32_t matched_writers(dds_entity_t reader);
std::uint32_t incompatible_offers(dds_entity_t reader);
dds_entity_t create_reader(const Participant& participant, dds_entity_t topic, const Qos& qos);

template <class T>
class Reader : public Entity {
 public:
  // max_samples: the most samples one take() returns (its storage is allocated here, once).
  Reader(const Participant& participant, const Topic<T>& topic, std::size_t max_samples = 64)
      : Entity(
            create_reader(participant, topic.handle(), TopicTraits<T>::qos(participant.config()))),
        data_(check(dds_create_readcondition(handle(), DDS_ANY_STATE), "dds_create_readcondition")),
        ptrs_(max_samples),
        infos_(max_samples) {}

  // Takes up to min(out.size(), max_samples) samples without waiting and returns how many hold
  // data; those are out[0..n) (out[i]'s info in info(i)). Instance notices without data (a
  // writer's dispose or unregister) are taken too and not counted. Samples come grouped by
  // instance, oldest first within one.
  std::size_t take(std::span<T> out) {
    const std::size_t n = std::min(out.size(), ptrs_.size());
    if (n == 0) return 0;
    for (std::size_t i = 0; i < n; ++i) ptrs_[i] = &out[i];
    const dds_return_t got =
        check(dds_take(handle(), ptrs_.data(), infos_.data(), n, static_cast<std::uint32_t>(n)),
              "dds_take");
    std::size_t valid = 0;
    for (std::size_t i = 0; i < static_cast<std::size_t>(got); ++i) {
      if (!infos_[i].valid_data) continue;
      if (i != valid) {
        // Swapping keeps every sequence buffer owned by exactly one sample.
        std::swap(out[valid], out[i]);
        std::swap(infos_[valid], infos_[i]);
      }
      ++valid;
    }
    return valid;
  }
  const dds_sample_info_t& info(std::size_t i) const { return infos_[i]; }

  // Triggered while samples are waiting to be taken.
  const Entity& data_condition() const { return data_; }

  DeadlineStatus deadline_missed() const { return poll_deadline_missed(handle()); }
  LivelinessStatus liveliness() const { return poll_liveliness(handle()); }
  std::uint32_t matched_writers() const { return dds::matched_writers(handle()); }
  // Writers of the topic seen but not matched because their QoS offers less than this reader
  // asks (a longer deadline or lease, best effort, ...), counted since the reader was created.
  std::uint32_t incompatible_offers() const { return dds::incompatible_offers(handle()); }

 private:
  Entity data_;
  std::vector<void*> ptrs_;
  std::vector<dds_sample_info_t> infos_;
};

// Samples to take into, with their sequence fields reserved at their bounds so a take never
// allocates; the sequences are freed again with the buffer.
template <class T>
class SampleBuffer {
 public:
  explicit SampleBuffer(std::size_t n) : samples_(n) {
    for (T& s : samples_) TopicTraits<T>::reserve(s);
  }
  SampleBuffer(SampleBuffer&&) noexcept = default;
  SampleBuffer& operator=(SampleBuffer&& other) noexcept {
    std::swap(samples_, other.samples_);
    return *this;
  }
  ~SampleBuffer() {
    for (T& s : samples_) dds_sample_free(&s, &TopicTraits<T>::descriptor(), DDS_FREE_CONTENTS);
  }
  std::span<T> span() { return samples_; }
  T& operator[](std::size_t i) { return samples_[i]; }
  std::size_t size() const { return samples_.size(); }

 private:
  std::vector<T> samples_;
};

// Waits for any attached entity to trigger: a reader's data_condition() (samples waiting) or a
// reader itself (deadline missed, liveliness changed: reader_status_mask).
class WaitSet : public Entity {
 public:
  explicit WaitSet(const Participant& participant);
  void attach(const Entity& entity, dds_attach_t token);
  void detach(const Entity& entity);
  // Blocks for at most `timeout`; returns how many attached entities are triggered (0: the
  // timeout passed), the first of their tokens in `triggered`.
  int wait(std::chrono::nanoseconds timeout, std::span<dds_attach_t> triggered = {}) const;
};

}  // namespace pinblast::dds
