#include "raii.h"

#include <algorithm>
#include <array>

namespace lifeline::dds {

DdsError::DdsError(const std::string& call, dds_return_t rc_)
    : std::runtime_error(call + ": " + dds_strretcode(-rc_)), rc(rc_) {}

dds_return_t check(dds_return_t rc, const char* call) {
  if (rc < 0) throw DdsError(call, rc);
  return rc;
}

Qos::Qos(std::int32_t depth) : q_(dds_create_qos()) {
  dds_qset_reliability(q_, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(q_, DDS_HISTORY_KEEP_LAST, depth);
  dds_qset_durability(q_, DDS_DURABILITY_VOLATILE);
  dds_qset_liveliness(q_, DDS_LIVELINESS_AUTOMATIC, lease_ns);
}

Qos::~Qos() {
  dds_delete_qos(q_);
}

std::string domain_config(const std::string& tag, const Network& network) {
  // MaxAutoParticipantIndex 64: one participant per node plus the master, far more than a
  // run has on one host; with domain ids up to 200 the highest port stays below 65535.
  std::string xml =
      "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain Id=\"any\">"
      "<General><Interfaces><NetworkInterface address=\"" +
      network.address +
      "\"/></Interfaces>"
      "<AllowMulticast>false</AllowMulticast></General>"
      "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
      "<MaxAutoParticipantIndex>64</MaxAutoParticipantIndex><Peers>";
  if (network.peers.empty()) xml += "<Peer address=\"" + network.address + "\"/>";
  for (const auto& peer : network.peers) xml += "<Peer address=\"" + peer + "\"/>";
  xml += "</Peers>";
  if (!tag.empty()) xml += "<Tag>" + tag + "</Tag>";
  xml += "<LeaseDuration>1 s</LeaseDuration></Discovery></Domain></CycloneDDS>";
  return xml;
}

std::string loopback_config(const std::string& tag) {
  return domain_config(tag, {});
}

Participant::Participant(dds_domainid_t domain, const std::string& tag, const Network& network)
    : domain_(check(dds_create_domain(domain, domain_config(tag, network).c_str()),
                    "dds_create_domain")),
      participant_(
          check(dds_create_participant(domain, nullptr, nullptr), "dds_create_participant")) {}

Topic make_topic(const Participant& p, const dds_topic_descriptor_t* desc, const char* name,
                 const Qos& qos) {
  return Topic(
      check(dds_create_topic(p.get(), desc, name, qos.get(), nullptr), "dds_create_topic"));
}

namespace {
// A publisher or subscriber (per `make_pub`) whose QoS names the partition.
template <class Make>
dds_entity_t with_partition(const Participant& p, const std::string& partition, Make make_pub,
                            const char* call) {
  dds_qos_t* q = dds_create_qos();
  if (!partition.empty()) dds_qset_partition1(q, partition.c_str());
  const dds_entity_t e = make_pub(p.get(), q, nullptr);
  dds_delete_qos(q);
  return check(e, call);
}
}  // namespace

Writer make_writer(const Participant& p, const Topic& t, const Qos& qos,
                   const std::string& partition) {
  const dds_entity_t pub =
      with_partition(p, partition, dds_create_publisher, "dds_create_publisher");
  const dds_entity_t w = dds_create_writer(pub, t.get(), qos.get(), nullptr);
  if (w < 0) dds_delete(pub);
  check(w, "dds_create_writer");
  return Writer(pub, w);
}

Reader make_reader(const Participant& p, const Topic& t, const Qos& qos,
                   const std::string& partition) {
  const dds_entity_t sub =
      with_partition(p, partition, dds_create_subscriber, "dds_create_subscriber");
  const dds_entity_t r = dds_create_reader(sub, t.get(), qos.get(), nullptr);
  if (r < 0) dds_delete(sub);
  check(r, "dds_create_reader");
  return Reader(sub, r);
}

WaitSet::WaitSet(const Participant& p)
    : ws_(check(dds_create_waitset(p.get()), "dds_create_waitset")) {}

void WaitSet::attach(dds_entity_t e, dds_attach_t tag) {
  check(dds_waitset_attach(ws_.get(), e, tag), "dds_waitset_attach");
}

bool WaitSet::wait_until(dds_time_t deadline) {
  return check(dds_waitset_wait_until(ws_.get(), nullptr, 0, deadline), "dds_waitset_wait") > 0;
}

Condition make_read_condition(const Reader& r) {
  return Condition(
      check(dds_create_readcondition(r.get(), DDS_ANY_STATE), "dds_create_readcondition"));
}

std::uint32_t matched_readers(const Writer& w) {
  dds_publication_matched_status_t st{};
  check(dds_get_publication_matched_status(w.get(), &st), "dds_get_publication_matched_status");
  return st.current_count;
}

std::uint32_t matched_writers(const Reader& r) {
  dds_subscription_matched_status_t st{};
  check(dds_get_subscription_matched_status(r.get(), &st), "dds_get_subscription_matched_status");
  return st.current_count;
}

bool writer_matched(const Reader& r, dds_instance_handle_t writer) {
  std::array<dds_instance_handle_t, 64> handles{};
  const dds_return_t n = dds_get_matched_publications(r.get(), handles.data(), handles.size());
  check(n, "dds_get_matched_publications");
  if (static_cast<std::size_t>(n) > handles.size()) return true;
  return std::find(handles.begin(), handles.begin() + n, writer) != handles.begin() + n;
}

}  // namespace lifeline::dds
