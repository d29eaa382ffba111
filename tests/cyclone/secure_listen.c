/*
 * A Cyclone DDS (C API, 0.10) subscriber of a sensor_msgs/msg/NavSatFix
 * topic, for tests/cyclone_security.rs: an implementation of DDS and of
 * DDS Security independent of RustDDS. Security, network and tracing come
 * from the Cyclone XML configuration the test passes in CYCLONEDDS_URI;
 * this program only reads.
 *
 *   secure_listen TOPIC DOMAIN COUNT TIMEOUT_S
 *
 * stdout: one JSON object per sample (every field of the message; doubles
 * printed with 17 significant digits, so they read back bit for bit), and
 * first a line {"guid":"..."} with this participant's GUID, as RustDDS
 * prints a GUID prefix (24 hex digits), so the test can find it in the
 * vessel's log.
 * stderr: progress (participant made, publisher matched, timing).
 * Exit status: 0 after COUNT samples; 3 on timeout; 1 when the participant,
 * topic or reader cannot be made (e.g. the security configuration was
 * refused by Cyclone itself); 2 on bad arguments.
 *
 * QoS: best effort, volatile, keep last 10, XCDR1: what the stack's
 * sensor-stream topics publish (usv_msgs::topics::NAV_CG_FIX).
 */
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dds/dds.h"
#include "NavSatFix.h"

static void json_string(const char *s)
{
  putchar('"');
  for (const unsigned char *p = (const unsigned char *)s; p && *p; p++) {
    if (*p == '"' || *p == '\\')
      printf("\\%c", *p);
    else if (*p < 0x20)
      printf("\\u%04x", *p);
    else
      putchar(*p);
  }
  putchar('"');
}

/* Strict JSON has no NaN or infinity: as strings, as cyclone_listen.py does. */
static void json_double(double v)
{
  if (isnan(v))
    printf("\"NaN\"");
  else if (isinf(v))
    printf(v > 0 ? "\"Infinity\"" : "\"-Infinity\"");
  else
    printf("%.17g", v);
}

static void print_sample(const sensor_msgs_msg_dds__NavSatFix_ *m)
{
  printf("{\"header\":{\"stamp\":{\"sec\":%" PRId32 ",\"nanosec\":%" PRIu32 "},\"frame_id\":",
         m->header.stamp.sec, m->header.stamp.nanosec);
  json_string(m->header.frame_id);
  printf("},\"status\":{\"status\":%d,\"service\":%u},\"latitude\":", (int)m->status.status,
         (unsigned)m->status.service);
  json_double(m->latitude);
  printf(",\"longitude\":");
  json_double(m->longitude);
  printf(",\"altitude\":");
  json_double(m->altitude);
  printf(",\"position_covariance\":[");
  for (int i = 0; i < 9; i++) {
    if (i)
      putchar(',');
    json_double(m->position_covariance[i]);
  }
  printf("],\"position_covariance_type\":%u}\n", (unsigned)m->position_covariance_type);
  fflush(stdout);
}

int main(int argc, char **argv)
{
  if (argc != 5) {
    fprintf(stderr, "usage: %s TOPIC DOMAIN COUNT TIMEOUT_S\n", argv[0]);
    return 2;
  }
  const char *topic_name = argv[1];
  char *end;
  unsigned long domain = strtoul(argv[2], &end, 10);
  if (*end || domain > 232) {
    fprintf(stderr, "secure_listen: DOMAIN %s: 0..232\n", argv[2]);
    return 2;
  }
  long count = strtol(argv[3], &end, 10);
  if (*end || count < 1) {
    fprintf(stderr, "secure_listen: COUNT %s: >= 1\n", argv[3]);
    return 2;
  }
  double timeout_s = strtod(argv[4], &end);
  if (*end || !(timeout_s > 0)) {
    fprintf(stderr, "secure_listen: TIMEOUT_S %s: > 0\n", argv[4]);
    return 2;
  }

  dds_time_t t0 = dds_time();
  dds_time_t deadline = t0 + (dds_duration_t)(timeout_s * 1e9);
  dds_entity_t pp = dds_create_participant((dds_domainid_t)domain, NULL, NULL);
  if (pp < 0) {
    fprintf(stderr, "secure_listen: cannot create the participant: %s\n", dds_strretcode(pp));
    return 1;
  }
  dds_guid_t guid;
  if (dds_get_guid(pp, &guid) == DDS_RETCODE_OK) {
    printf("{\"guid\":\"");
    for (int i = 0; i < 12; i++)
      printf("%02x", guid.v[i]);
    printf("\"}\n");
    fflush(stdout);
  }
  fprintf(stderr, "secure_listen: participant in domain %lu after %.3f s\n", domain, (dds_time() - t0) / 1e9);

  dds_entity_t topic = dds_create_topic(pp, &sensor_msgs_msg_dds__NavSatFix__desc, topic_name, NULL, NULL);
  if (topic < 0) {
    fprintf(stderr, "secure_listen: cannot create topic %s: %s\n", topic_name, dds_strretcode(topic));
    return 1;
  }
  dds_qos_t *qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
  dds_data_representation_id_t xcdr1[] = {DDS_DATA_REPRESENTATION_XCDR1};
  dds_qset_data_representation(qos, 1, xcdr1);
  dds_entity_t reader = dds_create_reader(pp, topic, qos, NULL);
  dds_delete_qos(qos);
  if (reader < 0) {
    fprintf(stderr, "secure_listen: cannot create the reader: %s\n", dds_strretcode(reader));
    return 1;
  }
  dds_entity_t ws = dds_create_waitset(pp);
  dds_entity_t cond = dds_create_readcondition(reader, DDS_ANY_STATE);
  dds_waitset_attach(ws, cond, reader);
  fprintf(stderr, "secure_listen: reader on %s (%s) after %.3f s\n", topic_name,
          sensor_msgs_msg_dds__NavSatFix__desc.m_typename, (dds_time() - t0) / 1e9);

  long received = 0;
  int matched = 0;
  int rc = 0;
  while (received < count) {
    dds_time_t now = dds_time();
    if (!matched) {
      dds_subscription_matched_status_t st;
      if (dds_get_subscription_matched_status(reader, &st) == DDS_RETCODE_OK && st.current_count > 0) {
        fprintf(stderr, "secure_listen: matched a publisher after %.3f s\n", (now - t0) / 1e9);
        matched = 1;
      }
    }
    if (now >= deadline) {
      fprintf(stderr, "secure_listen: timeout after %g s: %ld of %ld samples%s\n", timeout_s, received, count,
              matched ? "" : ", no publisher matched");
      rc = 3;
      break;
    }
    dds_duration_t wait = deadline - now < DDS_MSECS(100) ? deadline - now : DDS_MSECS(100);
    dds_waitset_wait(ws, NULL, 0, wait);
    void *samples[10] = {NULL};
    dds_sample_info_t infos[10];
    int n = dds_take(reader, samples, infos, 10, 10);
    for (int i = 0; i < n && received < count; i++) {
      if (!infos[i].valid_data)
        continue;
      if (received == 0)
        fprintf(stderr, "secure_listen: first sample after %.3f s\n", (dds_time() - t0) / 1e9);
      print_sample(samples[i]);
      received++;
    }
    if (n > 0)
      dds_return_loan(reader, samples, n);
  }
  if (rc == 0)
    fprintf(stderr, "secure_listen: %ld samples in %.3f s\n", received, (dds_time() - t0) / 1e9);
  dds_delete(pp);
  return rc;
}
