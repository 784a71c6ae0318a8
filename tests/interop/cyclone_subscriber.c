/* A Cyclone DDS subscriber of coflow's mocap pose topic, compiled from the same IDL by
 * Cyclone's idlc: proves that another vendor reads coflow's wire format.
 * Usage: cyclone_subscriber DOMAIN TOPIC COUNT TIMEOUT_S
 * Prints "READY", then one line per sample, then "DONE n" (exit 0) or "TIMEOUT n" (exit 3).
 * The network configuration (loopback only, no multicast) comes from CYCLONEDDS_URI. */
#include <dds/dds.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "sensing.h"

int main(int argc, char** argv) {
  if (argc != 5) {
    fprintf(stderr, "usage: %s DOMAIN TOPIC COUNT TIMEOUT_S\n", argv[0]);
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)atoi(argv[1]);
  const int want = atoi(argv[3]);
  const double timeout_s = atof(argv[4]);
  const dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "dds_create_participant: %s\n", dds_strretcode(-participant));
    return 1;
  }
  const dds_entity_t topic =
      dds_create_topic(participant, &coflow_msg_MocapPose_desc, argv[2], NULL, NULL);
  if (topic < 0) {
    fprintf(stderr, "dds_create_topic: %s\n", dds_strretcode(-topic));
    return 1;
  }
  const dds_entity_t reader = dds_create_reader(participant, topic, NULL, NULL);
  if (reader < 0) {
    fprintf(stderr, "dds_create_reader: %s\n", dds_strretcode(-reader));
    return 1;
  }
  printf("READY\n");
  fflush(stdout);
  int got = 0;
  const dds_time_t until = dds_time() + (dds_time_t)(timeout_s * 1e9);
  while (got < want && dds_time() < until) {
    coflow_msg_MocapPose sample;
    void* samples[1] = {&sample};
    dds_sample_info_t info[1];
    const dds_return_t n = dds_take(reader, samples, info, 1, 1);
    if (n > 0 && info[0].valid_data) {
      ++got;
      printf("sample body_id=%u frame=%llu x=%.3f y=%.3f z=%.3f qw=%.3f valid=%d\n", sample.body_id,
             (unsigned long long)sample.frame_number, sample.position_m.x, sample.position_m.y,
             sample.position_m.z, sample.orientation.w, sample.valid ? 1 : 0);
      fflush(stdout);
    } else {
      dds_sleepfor(DDS_MSECS(2));
    }
  }
  printf("%s %d\n", got >= want ? "DONE" : "TIMEOUT", got);
  dds_delete(participant);
  return got >= want ? 0 : 3;
}
