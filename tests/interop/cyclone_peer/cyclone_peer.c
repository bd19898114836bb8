/* An independent DDS peer built on Eclipse Cyclone DDS (another vendor): it drives
 * the vehicle through the ROS 2 topic rt/cmd_vel (geometry_msgs Twist) and reads
 * rt/rover/state, with types compiled by Cyclone's own idlc from roverlink's IDL.
 *
 *   cyclone_peer <domain> <vehicle_id> <vx_mps> <duration_s> [--also-rover-cmd]
 *
 * --also-rover-cmd: publish rover::msg::BodyTwistCommand on rt/rover/cmd too (the
 * security tests use the peer as a rogue on both command topics).
 *
 * Prints one line per state sample it reads ("state seq mode x wheel0") and a final
 * summary line "summary states=N moved_m=D driving=0|1". Exit 0 when it read state
 * and saw the vehicle drive forward, 1 otherwise, 2 on usage errors. Network: set
 * CYCLONEDDS_URI to a loopback-only configuration (the test does).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dds/dds.h"
#include "geometry_msgs.h"
#include "rover_msgs.h"

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char** argv) {
  if (argc != 5 && !(argc == 6 && strcmp(argv[5], "--also-rover-cmd") == 0)) {
    fprintf(stderr, "usage: cyclone_peer <domain> <vehicle_id> <vx_mps> <duration_s> [--also-rover-cmd]\n");
    return 2;
  }
  const int also_rover_cmd = argc == 6;
  const dds_domainid_t domain = (dds_domainid_t)atoi(argv[1]);
  const char* vehicle_id = argv[2];
  const double vx = atof(argv[3]);
  const double duration_s = atof(argv[4]);

  dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "cyclone_peer: dds_create_participant: %s\n", dds_strretcode(-participant));
    return 1;
  }
  /* Same QoS as roverlink's topic table: cmd_vel reliable keep-last 10, state best effort. */
  dds_qos_t* cmd_qos = dds_create_qos();
  dds_qset_reliability(cmd_qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(cmd_qos, DDS_HISTORY_KEEP_LAST, 10);
  dds_entity_t cmd_topic = dds_create_topic(participant, &geometry_msgs_msg_dds__Twist__desc,
                                            "rt/cmd_vel", cmd_qos, NULL);
  dds_entity_t writer = dds_create_writer(participant, cmd_topic, cmd_qos, NULL);

  dds_qos_t* state_qos = dds_create_qos();
  dds_qset_reliability(state_qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(state_qos, DDS_HISTORY_KEEP_LAST, 1);
  dds_qos_t* rover_cmd_qos = dds_create_qos();
  dds_qset_reliability(rover_cmd_qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(rover_cmd_qos, DDS_HISTORY_KEEP_LAST, 1);
  dds_entity_t rover_cmd_writer = 0;
  if (also_rover_cmd) {
    dds_entity_t rover_cmd_topic = dds_create_topic(participant, &rover_msg_BodyTwistCommand_desc,
                                                    "rt/rover/cmd", rover_cmd_qos, NULL);
    rover_cmd_writer = dds_create_writer(participant, rover_cmd_topic, rover_cmd_qos, NULL);
    if (rover_cmd_topic < 0 || rover_cmd_writer < 0) {
      fprintf(stderr, "cyclone_peer: cannot create the rt/rover/cmd writer\n");
      return 1;
    }
  }

  dds_entity_t state_topic = dds_create_topic(participant, &rover_msg_VehicleState_desc,
                                              "rt/rover/state", state_qos, NULL);
  dds_entity_t reader = dds_create_reader(participant, state_topic, state_qos, NULL);
  if (cmd_topic < 0 || writer < 0 || state_topic < 0 || reader < 0) {
    fprintf(stderr, "cyclone_peer: cannot create endpoints\n");
    return 1;
  }

  int states = 0;
  int driving = 0;
  double x0 = 0.0, x_last = 0.0;
  const double start = now_s();
  void* samples[1] = {NULL};
  dds_sample_info_t infos[1];
  while (now_s() - start < duration_s) {
    geometry_msgs_msg_dds__Twist_ cmd;
    memset(&cmd, 0, sizeof(cmd));
    cmd.linear.x = vx;
    dds_write(writer, &cmd);
    if (also_rover_cmd) {
      struct timespec wall;
      clock_gettime(CLOCK_REALTIME, &wall);
      static unsigned long long seq = 0;
      if (seq == 0) seq = (unsigned long long)wall.tv_sec * 1000000ULL;
      rover_msg_BodyTwistCommand body;
      memset(&body, 0, sizeof(body));
      body.vehicle_id = (char*)vehicle_id;
      body.operator_id = (char*)"cyclone_peer";
      body.stamp_ns = (int64_t)wall.tv_sec * 1000000000LL + wall.tv_nsec;
      body.seq = ++seq;
      body.twist.linear_mps.x = vx;
      body.enable = true;
      dds_write(rover_cmd_writer, &body);
    }

    samples[0] = NULL;
    int n;
    while ((n = dds_take(reader, samples, infos, 1, 1)) > 0) {
      if (!infos[0].valid_data) continue;
      const rover_msg_VehicleState* s = (const rover_msg_VehicleState*)samples[0];
      if (strcmp(s->vehicle_id, vehicle_id) != 0) continue;
      if (states == 0) x0 = s->position_w_m.x;
      x_last = s->position_w_m.x;
      ++states;
      if (s->mode == rover_msg_MODE_DRIVING) driving = 1;
      if (states % 25 == 1) {
        printf("state seq=%llu mode=%d x=%.4f wheel0=%.4f source=%s\n",
               (unsigned long long)s->seq, (int)s->mode, s->position_w_m.x,
               s->wheel_rate_command_radps[0], s->command_source);
        fflush(stdout);
      }
    }
    if (samples[0] != NULL) dds_return_loan(reader, samples, 1);
    dds_sleepfor(DDS_MSECS(20)); /* 50 Hz commands */
  }
  /* Stop: a zero twist, then leave (the vehicle's watchdog covers the rest). */
  geometry_msgs_msg_dds__Twist_ stop;
  memset(&stop, 0, sizeof(stop));
  dds_write(writer, &stop);
  printf("summary states=%d moved_m=%.4f driving=%d\n", states, x_last - x0, driving);
  dds_delete_qos(cmd_qos);
  dds_delete_qos(state_qos);
  dds_delete_qos(rover_cmd_qos);
  dds_delete(participant);
  return (states > 0 && driving && x_last - x0 > 0.05) ? 0 : 1;
}
