/* keystore_smoke: proves a keystore made by tools/dive-keystore is accepted by Cyclone DDS 0.10's builtin
 * security plugins and that its permissions are enforced locally, with nothing but the C API.
 *
 *   keystore_smoke KEYSTORE ENCLAVE DOMAIN CHECK...
 *   CHECK = w:TOPIC=allow | w:TOPIC=deny | r:TOPIC=allow | r:TOPIC=deny     (local: may I create it?)
 *           TOPIC@PARTITION: the endpoint in that partition instead of the default one
 *         | send:TOPIC=SEQ:TIMEOUT_S   write one sample (seq SEQ), serve it until a reader matched and left
 *         | recv:TOPIC=SEQ:TIMEOUT_S   wait for that sample from another process (the handshake and the
 *                                      encrypted data path work)
 *         | none:TOPIC=SEQ:TIMEOUT_S   no such sample may arrive within TIMEOUT_S
 *
 * Creates one participant: secured from KEYSTORE/enclaves/ENCLAVE, or plain when ENCLAVE is "-" (an
 * outsider without credentials). Then for each CHECK a writer or reader on TOPIC (the VehicleState type:
 * access control looks at topic names only) and compares what Cyclone did with the expectation. Exit 0
 * when every check matched, 1 when one did not, 2 when the participant could not be created (bad
 * credentials) or the arguments are wrong. send/recv/none use reliable, transient-local, keep-last-1
 * endpoints, so the order in which the processes start does not matter. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dds/dds.h"
#include "dive.h"

#define PLUGIN_DIR "/usr/lib/x86_64-linux-gnu/libddsc0debian/"

static int set_file_prop(dds_qos_t *qos, const char *name, const char *dir, const char *file)
{
  char value[4096];
  int n = snprintf(value, sizeof value, "file:%s/%s", dir, file);
  if (n < 0 || (size_t)n >= sizeof value)
  {
    fprintf(stderr, "keystore_smoke: path too long: %s/%s\n", dir, file);
    return -1;
  }
  dds_qset_prop(qos, name, value);
  return 0;
}

static dds_qos_t *security_qos(const char *keystore, const char *enclave)
{
  char dir[2048];
  int n = snprintf(dir, sizeof dir, "%s/enclaves/%s", keystore, enclave);
  if (n < 0 || (size_t)n >= sizeof dir)
    return NULL;
  dds_qos_t *qos = dds_create_qos();
  dds_qset_prop(qos, "dds.sec.auth.library.path", PLUGIN_DIR "libdds_security_auth.so");
  dds_qset_prop(qos, "dds.sec.auth.library.init", "init_authentication");
  dds_qset_prop(qos, "dds.sec.auth.library.finalize", "finalize_authentication");
  dds_qset_prop(qos, "dds.sec.crypto.library.path", PLUGIN_DIR "libdds_security_crypto.so");
  dds_qset_prop(qos, "dds.sec.crypto.library.init", "init_crypto");
  dds_qset_prop(qos, "dds.sec.crypto.library.finalize", "finalize_crypto");
  dds_qset_prop(qos, "dds.sec.access.library.path", PLUGIN_DIR "libdds_security_ac.so");
  dds_qset_prop(qos, "dds.sec.access.library.init", "init_access_control");
  dds_qset_prop(qos, "dds.sec.access.library.finalize", "finalize_access_control");
  if (set_file_prop(qos, "dds.sec.auth.identity_ca", dir, "identity_ca.cert.pem") != 0 ||
      set_file_prop(qos, "dds.sec.auth.identity_certificate", dir, "cert.pem") != 0 ||
      set_file_prop(qos, "dds.sec.auth.private_key", dir, "key.pem") != 0 ||
      set_file_prop(qos, "dds.sec.access.permissions_ca", dir, "permissions_ca.cert.pem") != 0 ||
      set_file_prop(qos, "dds.sec.access.governance", dir, "governance.p7s") != 0 ||
      set_file_prop(qos, "dds.sec.access.permissions", dir, "permissions.p7s") != 0)
  {
    dds_delete_qos(qos);
    return NULL;
  }
  return qos;
}

static dds_qos_t *exchange_qos(void)
{
  dds_qos_t *qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  return qos;
}

/* send: one sample, then serve it until a reader has matched and gone again (the receiving process exits
 * once it has the sample), bounded by the timeout. Acknowledgements are not enough: a fresh reader can ack
 * before the historical sample reached it, and the writer exiting then loses it. */
static int run_send(dds_entity_t participant, dds_entity_t topic, const char *topic_name, uint64_t seq,
                    dds_duration_t timeout)
{
  dds_qos_t *qos = exchange_qos();
  dds_entity_t writer = dds_create_writer(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  if (writer < 0)
  {
    printf("FAIL send   %-26s writer: %s\n", topic_name, dds_strretcode(writer));
    return 0;
  }
  dive_VehicleState sample;
  memset(&sample, 0, sizeof sample);
  (void)snprintf(sample.vehicle_id, sizeof sample.vehicle_id, "smoke");
  sample.seq = seq;
  dds_return_t rc = dds_write(writer, &sample);
  if (rc != DDS_RETCODE_OK)
  {
    printf("FAIL send   %-26s write: %s\n", topic_name, dds_strretcode(rc));
    return 0;
  }
  rc = dds_set_status_mask(writer, DDS_PUBLICATION_MATCHED_STATUS);
  dds_entity_t ws = dds_create_waitset(participant);
  if (rc != DDS_RETCODE_OK || ws < 0 || dds_waitset_attach(ws, writer, writer) != DDS_RETCODE_OK)
  {
    printf("FAIL send   %-26s waitset setup failed\n", topic_name);
    return 0;
  }
  const dds_time_t start = dds_time(), deadline = start + timeout;
  dds_publication_matched_status_t m = {0};
  uint32_t total = 0;
  while ((rc = dds_get_publication_matched_status(writer, &m)) == DDS_RETCODE_OK &&
         ((total += m.total_count_change) == 0 || m.current_count > 0) && dds_time() < deadline)
    (void)dds_waitset_wait_until(ws, NULL, 0, deadline);
  const int ok = rc == DDS_RETCODE_OK && total > 0 && m.current_count == 0;
  printf("%s send   %-26s seq %llu, %s after %.2f s\n", ok ? "ok  " : "FAIL", topic_name, (unsigned long long)seq,
         total == 0 ? "no reader matched" : ok ? "a reader matched and left" : "reader still there",
         (double)(dds_time() - start) / 1e9);
  return ok;
}

/* recv (want == 1) / none (want == 0): is a sample with this seq taken before the timeout? */
static int run_recv(dds_entity_t participant, dds_entity_t topic, const char *topic_name, uint64_t seq,
                    dds_duration_t timeout, int want)
{
  const char *what = want ? "recv" : "none";
  dds_qos_t *qos = exchange_qos();
  dds_entity_t reader = dds_create_reader(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  dds_entity_t ws = reader < 0 ? reader : dds_create_waitset(participant);
  dds_entity_t cond = ws < 0 ? ws : dds_create_readcondition(reader, DDS_ANY_STATE);
  if (cond < 0 || dds_waitset_attach(ws, cond, cond) != DDS_RETCODE_OK)
  {
    printf("FAIL %s   %-26s reader setup: %s\n", what, topic_name, dds_strretcode(cond));
    return 0;
  }
  const dds_time_t start = dds_time(), deadline = start + timeout;
  int got = 0;
  while (!got && dds_time() < deadline)
  {
    (void)dds_waitset_wait_until(ws, NULL, 0, deadline);
    void *ptrs[1] = {NULL};
    dds_sample_info_t info[1];
    dds_return_t n;
    while (!got && (n = dds_take(reader, ptrs, info, 1, 1)) > 0)
    {
      const dive_VehicleState *v = ptrs[0];
      got = info[0].valid_data && v->seq == seq;
      (void)dds_return_loan(reader, ptrs, n);
    }
  }
  printf("%s %s   %-26s seq %llu %s after %.2f s\n", got == want ? "ok  " : "FAIL", what, topic_name,
         (unsigned long long)seq, got ? "received" : "not received", (double)(dds_time() - start) / 1e9);
  return got == want;
}

static int run_exchange(dds_entity_t participant, const char *check)
{
  char kind[8], topic_name[256];
  unsigned long long seq;
  double timeout_s;
  if (sscanf(check, "%7[a-z]:%255[^=]=%llu:%lf", kind, topic_name, &seq, &timeout_s) != 4 || timeout_s <= 0)
  {
    fprintf(stderr, "keystore_smoke: bad check '%s' (send|recv|none:TOPIC=SEQ:TIMEOUT_S)\n", check);
    return -1;
  }
  dds_entity_t topic = dds_create_topic(participant, &dive_VehicleState_desc, topic_name, NULL, NULL);
  if (topic < 0)
  {
    printf("FAIL %s   %-26s topic: %s\n", kind, topic_name, dds_strretcode(topic));
    return 0;
  }
  const dds_duration_t timeout = (dds_duration_t)(timeout_s * 1e9);
  if (strcmp(kind, "send") == 0)
    return run_send(participant, topic, topic_name, seq, timeout);
  if (strcmp(kind, "recv") == 0 || strcmp(kind, "none") == 0)
    return run_recv(participant, topic, topic_name, seq, timeout, strcmp(kind, "recv") == 0);
  fprintf(stderr, "keystore_smoke: bad check '%s'\n", check);
  return -1;
}

/* One CHECK: returns 1 when Cyclone's answer matched the expectation, 0 when not, -1 on a bad argument. */
static int run_check(dds_entity_t participant, const char *check)
{
  if (strncmp(check, "send:", 5) == 0 || strncmp(check, "recv:", 5) == 0 || strncmp(check, "none:", 5) == 0)
    return run_exchange(participant, check);
  char kind, topic_name[256], expect[16];
  if (sscanf(check, "%c:%255[^=]=%15s", &kind, topic_name, expect) != 3 || (kind != 'w' && kind != 'r') ||
      (strcmp(expect, "allow") != 0 && strcmp(expect, "deny") != 0))
  {
    fprintf(stderr, "keystore_smoke: bad check '%s' (w:TOPIC=allow|deny or r:TOPIC=allow|deny)\n", check);
    return -1;
  }
  const int want_allowed = strcmp(expect, "allow") == 0;
  /* TOPIC@PARTITION: the endpoint in that partition (access control checks it against the grant). */
  char *at = strchr(topic_name, '@');
  dds_qos_t *qos = dds_create_qos();
  if (at != NULL)
  {
    *at = '\0';
    dds_qset_partition1(qos, at + 1);
  }
  dds_entity_t topic = dds_create_topic(participant, &dive_VehicleState_desc, topic_name, NULL, NULL);
  dds_entity_t endpoint = topic;
  if (topic >= 0)
    endpoint = kind == 'w' ? dds_create_writer(participant, topic, qos, NULL)
                           : dds_create_reader(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  if (at != NULL)
    *at = '@';
  const int allowed = endpoint >= 0;
  printf("%s %-6s %-26s %s%s%s\n", allowed == want_allowed ? "ok  " : "FAIL", kind == 'w' ? "writer" : "reader",
         topic_name, allowed ? "allowed" : "denied", allowed ? "" : ": ", allowed ? "" : dds_strretcode(endpoint));
  if (endpoint >= 0 && endpoint != topic)
  {
    dds_return_t rc = dds_delete(endpoint);
    if (rc != DDS_RETCODE_OK)
      fprintf(stderr, "keystore_smoke: dds_delete: %s\n", dds_strretcode(rc));
  }
  /* The topic stays: deleting and re-creating it per check gains nothing, the participant owns it. */
  return allowed == want_allowed;
}

int main(int argc, char **argv)
{
  if (argc < 5)
  {
    fprintf(stderr, "usage: %s KEYSTORE ENCLAVE DOMAIN CHECK...\n", argv[0]);
    return 2;
  }
  char *end = NULL;
  const long domain = strtol(argv[3], &end, 10);
  if (end == argv[3] || *end != '\0' || domain < 0 || domain > 230)
  {
    fprintf(stderr, "keystore_smoke: DOMAIN must be 0..230, got '%s'\n", argv[3]);
    return 2;
  }
  const int insecure = strcmp(argv[2], "-") == 0;
  dds_qos_t *qos = insecure ? dds_create_qos() : security_qos(argv[1], argv[2]);
  if (qos == NULL)
  {
    fprintf(stderr, "keystore_smoke: keystore path too long\n");
    return 2;
  }
  const dds_entity_t participant = dds_create_participant((dds_domainid_t)domain, qos, NULL);
  dds_delete_qos(qos);
  if (participant < 0)
  {
    fprintf(stderr, "keystore_smoke: secured participant for enclave %s refused: %s\n", argv[2],
            dds_strretcode(participant));
    return 2;
  }
  printf("ok   participant (%s %s, domain %ld)\n", insecure ? "no credentials" : "enclave", insecure ? "" : argv[2],
         domain);
  int status = 0;
  for (int i = 4; i < argc; i++)
  {
    const int r = run_check(participant, argv[i]);
    if (r < 0)
      status = 2;
    else if (r == 0 && status == 0)
      status = 1;
  }
  const dds_return_t rc = dds_delete(participant);
  if (rc != DDS_RETCODE_OK)
  {
    fprintf(stderr, "keystore_smoke: dds_delete(participant): %s\n", dds_strretcode(rc));
    return 1;
  }
  return status;
}
