// A thin RAII layer over the Cyclone DDS C API (Debian ships no cyclonedds-cxx): move-only
// owners that dds_delete their entity, return codes turned into exceptions, and the one QoS
// and loopback configuration every Lifeline reader and writer uses.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace lifeline::dds {

// A failed DDS call: "dds_create_writer: Bad parameter".
struct DdsError : std::runtime_error {
  DdsError(const std::string& call, dds_return_t rc);
  dds_return_t rc;
};

// Returns rc when it is not negative (an entity or a count), else throws DdsError.
dds_return_t check(dds_return_t rc, const char* call);

// Points an IDL sequence at a vector's elements without copying (the sequence does not own
// them), so preallocated samples are written and read without allocating.
template <class Seq, class T>
void point(Seq& seq, std::vector<T>& v) {
  seq._buffer = v.data();
  seq._length = seq._maximum = static_cast<std::uint32_t>(v.size());
  seq._release = false;
}

// Owns one entity; deleting it deletes its children too (DDS semantics).
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t e) : e_(e) {}
  ~Entity() { reset(); }
  Entity(Entity&& o) noexcept : e_(std::exchange(o.e_, 0)) {}
  Entity& operator=(Entity&& o) noexcept {
    if (this != &o) {
      reset();
      e_ = std::exchange(o.e_, 0);
    }
    return *this;
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  dds_entity_t get() const { return e_; }
  void reset() {
    if (e_ > 0) dds_delete(e_);
    e_ = 0;
  }

 private:
  dds_entity_t e_ = 0;
};

// Distinct types so a reader cannot be passed where a writer is wanted.
struct Topic : Entity {
  using Entity::Entity;
};
// A writer or reader in a publisher or subscriber of its own (which carries the partition);
// owning the parent deletes both.
class Endpoint {
 public:
  Endpoint() = default;
  Endpoint(dds_entity_t parent, dds_entity_t e) : parent_(parent), e_(e) {}
  dds_entity_t get() const { return e_; }

 private:
  Entity parent_;
  dds_entity_t e_ = 0;
};
struct Writer : Endpoint {
  using Endpoint::Endpoint;
};
struct Reader : Endpoint {
  using Endpoint::Endpoint;
};
struct Condition : Entity {  // read or guard condition
  using Entity::Entity;
};

// The QoS of every Lifeline topic, reader and writer: RELIABLE, KEEP_LAST `depth` (the
// protocol has at most one command per node and one result per node in flight, so a depth
// above the node count never drops a sample), VOLATILE (nothing is replayed to late
// joiners: both sides wait for matching first), AUTOMATIC liveliness with a short lease so
// that a killed process is noticed within it.
class Qos {
 public:
  explicit Qos(std::int32_t depth);
  ~Qos();
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  const dds_qos_t* get() const { return q_; }
  dds_qos_t* get() { return q_; }
  static constexpr std::int64_t lease_ns = 500'000'000;

 private:
  dds_qos_t* q_;
};

// The network a participant uses. The default is loopback only, for runs on one machine;
// across machines every process names its own address and the others' (unicast discovery,
// no multicast, so it works on networks that block it and stays on the interface given).
struct Network {
  std::string address = "127.0.0.1";  // the interface to use, by its IPv4 address
  std::vector<std::string> peers;     // hosts to discover; empty: this address only
};

// The configuration of one domain: the interface given and nothing else, no multicast,
// unicast discovery of the peers (so ParticipantIndex must be auto, with room for every
// process on a host), the run's tag so that two runs in one domain never match, and a
// short lease so that a dead process is noticed soon.
std::string domain_config(const std::string& tag, const Network& network);
std::string loopback_config(const std::string& tag);  // domain_config(tag, {})

// One domain configured in-process (no CYCLONEDDS_URI needed) and a participant in it.
class Participant {
 public:
  Participant(dds_domainid_t domain, const std::string& tag, const Network& network = {});
  dds_entity_t get() const { return participant_.get(); }
  // domain ids 1..200: ports stay in range with MaxAutoParticipantIndex (see config).
  static dds_domainid_t domain_for(std::uint64_t run_id) {
    return static_cast<dds_domainid_t>(1 + run_id % 200);
  }

 private:
  Entity domain_;  // destroyed last (members are destroyed in reverse order)
  Entity participant_;
};

Topic make_topic(const Participant& p, const dds_topic_descriptor_t* desc, const char* name,
                 const Qos& qos);
// A writer or reader in a publisher/subscriber of its own, in `partition` ("" = default).
Writer make_writer(const Participant& p, const Topic& t, const Qos& qos,
                   const std::string& partition);
Reader make_reader(const Participant& p, const Topic& t, const Qos& qos,
                   const std::string& partition);

// A waitset; attached entities trigger it (readers by their status mask).
class WaitSet {
 public:
  explicit WaitSet(const Participant& p);
  void attach(dds_entity_t e, dds_attach_t tag);
  // True if something triggered before the absolute deadline (dds_time()-based).
  bool wait_until(dds_time_t deadline);
  dds_entity_t get() const { return ws_.get(); }

 private:
  Entity ws_;
};

// Condition that triggers while the reader holds samples not yet taken.
Condition make_read_condition(const Reader& r);

// Publication / subscription matches so far (waiting for them before the first write).
std::uint32_t matched_readers(const Writer& w);
std::uint32_t matched_writers(const Reader& r);
// Whether the writer with this instance handle is still matched with the reader (true when
// more writers match than can be listed without allocating: it cannot be ruled out).
bool writer_matched(const Reader& r, dds_instance_handle_t writer);

}  // namespace lifeline::dds
