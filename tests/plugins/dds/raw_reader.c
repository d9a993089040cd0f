/* raw_reader: a subscriber written directly against the Cyclone DDS C API and the C types idlc makes
 * from plugins/dds/idl, without any pipekit code: what a ROS 2-less (or a ROS 2) program on the same
 * domain sees of what dds_publisher writes. It prints one line per sample, every field in order, and
 * the encapsulation header of the first serialised sample, for layout_test.cpp to check.
 *
 *   raw_reader DOMAIN DDS_TOPIC KIND COUNT
 *   KIND: image | camera_info | detections | pose | joint_state | localised
 *
 *   raw_reader DOMAIN DDS_TOPIC latched_writer HOLD_S
 *   writes two pipekit_msgs/LocalisedObjects (2 then 3 items, stamps 6 and 7 ns) with transient-local
 *   durability and history depth 1, prints "written", and stays HOLD_S seconds.
 */
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pipekit_msgs.h"
#include "ros2_msgs.h"

static const char* s(const char* p) { return p != NULL ? p : "(null)"; }

static void print_header(const std_msgs_msg_dds__Header_* h) {
  printf(" %" PRId32 " %" PRIu32 " %s", h->stamp.sec, h->stamp.nanosec, s(h->frame_id));
}

static void print_pose(const geometry_msgs_msg_dds__Pose_* p) {
  printf(" %.17g %.17g %.17g %.17g %.17g %.17g %.17g", p->position.x, p->position.y, p->position.z, p->orientation.x,
         p->orientation.y, p->orientation.z, p->orientation.w);
}

static void print_sample(const char* kind, const void* sample) {
  if (strcmp(kind, "image") == 0) {
    const sensor_msgs_msg_dds__Image_* m = sample;
    uint32_t sum = 0;
    for (uint32_t i = 0; i < m->data._length; ++i) sum = sum * 31u + m->data._buffer[i];
    printf("image");
    print_header(&m->header);
    printf(" %" PRIu32 " %" PRIu32 " %s %u %" PRIu32 " %" PRIu32 " %" PRIu32 "\n", m->height, m->width, s(m->encoding),
           (unsigned)m->is_bigendian, m->step, m->data._length, sum);
  } else if (strcmp(kind, "camera_info") == 0) {
    const sensor_msgs_msg_dds__CameraInfo_* m = sample;
    printf("camera_info");
    print_header(&m->header);
    printf(" %" PRIu32 " %" PRIu32 " %s d", m->height, m->width, s(m->distortion_model));
    for (uint32_t i = 0; i < m->d._length; ++i) printf(" %.17g", m->d._buffer[i]);
    printf(" k");
    for (int i = 0; i < 9; ++i) printf(" %.17g", m->k[i]);
    printf(" r");
    for (int i = 0; i < 9; ++i) printf(" %.17g", m->r[i]);
    printf(" p");
    for (int i = 0; i < 12; ++i) printf(" %.17g", m->p[i]);
    printf(" %" PRIu32 " %" PRIu32 " roi %" PRIu32 " %" PRIu32 " %" PRIu32 " %" PRIu32 " %d\n", m->binning_x,
           m->binning_y, m->roi.x_offset, m->roi.y_offset, m->roi.height, m->roi.width, m->roi.do_rectify ? 1 : 0);
  } else if (strcmp(kind, "detections") == 0) {
    const vision_msgs_msg_dds__Detection2DArray_* m = sample;
    printf("detections");
    print_header(&m->header);
    printf(" %" PRIu32 "\n", m->detections._length);
    for (uint32_t i = 0; i < m->detections._length; ++i) {
      const vision_msgs_msg_dds__Detection2D_* d = &m->detections._buffer[i];
      printf("det");
      print_header(&d->header);
      printf(" %" PRIu32, d->results._length);
      for (uint32_t j = 0; j < d->results._length; ++j) {
        const vision_msgs_msg_dds__ObjectHypothesisWithPose_* h = &d->results._buffer[j];
        printf(" %s %.17g", s(h->hypothesis.class_id), h->hypothesis.score);
        print_pose(&h->pose.pose);
        double cov = 0;
        for (int k = 0; k < 36; ++k) cov += h->pose.covariance[k];
        printf(" %.17g", cov);
      }
      printf(" %.17g %.17g %.17g %.17g %.17g %s\n", d->bbox.center.position.x, d->bbox.center.position.y,
             d->bbox.center.theta, d->bbox.size_x, d->bbox.size_y, s(d->id));
    }
  } else if (strcmp(kind, "pose") == 0) {
    const geometry_msgs_msg_dds__PoseStamped_* m = sample;
    printf("pose");
    print_header(&m->header);
    print_pose(&m->pose);
    printf("\n");
  } else if (strcmp(kind, "joint_state") == 0) {
    const sensor_msgs_msg_dds__JointState_* m = sample;
    printf("joint_state");
    print_header(&m->header);
    printf(" %" PRIu32, m->name._length);
    for (uint32_t i = 0; i < m->name._length; ++i) printf(" %s", s(m->name._buffer[i]));
    printf(" %" PRIu32, m->position._length);
    for (uint32_t i = 0; i < m->position._length; ++i) printf(" %.17g", m->position._buffer[i]);
    printf(" %" PRIu32 " %" PRIu32 "\n", m->velocity._length, m->effort._length);
  } else if (strcmp(kind, "localised") == 0) {
    const pipekit_msgs_msg_dds__LocalisedObjects_* m = sample;
    printf("localised");
    print_header(&m->header);
    print_pose(&m->x_bc);
    printf(" %" PRIu32 "\n", m->items._length);
    for (uint32_t i = 0; i < m->items._length; ++i) {
      const pipekit_msgs_msg_dds__LocalisedObject_* o = &m->items._buffer[i];
      printf("object %" PRId32 " %s %.9g %.9g %.9g %.9g %.9g %.17g %.17g %.17g %.17g %" PRId32 " %u %s\n",
             o->detection.class_id, s(o->detection.label), o->detection.score, o->detection.x1, o->detection.y1,
             o->detection.x2, o->detection.y2, o->p_b.x, o->p_b.y, o->p_b.z, o->height_m, o->points,
             (unsigned)o->quality, s(o->reason));
    }
  }
  fflush(stdout);
}

static const dds_topic_descriptor_t* descriptor(const char* kind) {
  if (strcmp(kind, "image") == 0) return &sensor_msgs_msg_dds__Image__desc;
  if (strcmp(kind, "camera_info") == 0) return &sensor_msgs_msg_dds__CameraInfo__desc;
  if (strcmp(kind, "detections") == 0) return &vision_msgs_msg_dds__Detection2DArray__desc;
  if (strcmp(kind, "pose") == 0) return &geometry_msgs_msg_dds__PoseStamped__desc;
  if (strcmp(kind, "joint_state") == 0) return &sensor_msgs_msg_dds__JointState__desc;
  if (strcmp(kind, "localised") == 0) return &pipekit_msgs_msg_dds__LocalisedObjects__desc;
  return NULL;
}

int main(int argc, char** argv) {
  if (argc != 5) {
    fprintf(stderr, "usage: raw_reader DOMAIN DDS_TOPIC KIND COUNT\n");
    return 2;
  }
  const int domain = atoi(argv[1]);
  const char* topic_name = argv[2];
  const char* kind = argv[3];
  const int count = atoi(argv[4]);
  const int writer_mode = strcmp(kind, "latched_writer") == 0;
  const dds_topic_descriptor_t* desc = writer_mode ? &pipekit_msgs_msg_dds__LocalisedObjects__desc : descriptor(kind);
  if (desc == NULL) {
    fprintf(stderr, "raw_reader: unknown kind %s\n", kind);
    return 2;
  }
  /* The loopback-only configuration dds_publisher uses by default, written out by hand. */
  char config[1024];
  snprintf(config, sizeof config,
           "<CycloneDDS><Domain Id=\"%d\"><General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
           "<AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex>"
           "<MaxAutoParticipantIndex>31</MaxAutoParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers>"
           "</Discovery></Domain></CycloneDDS>",
           domain);
  const dds_entity_t dom = dds_create_domain((dds_domainid_t)domain, config);
  const dds_entity_t pp = dds_create_participant((dds_domainid_t)domain, NULL, NULL);
  if (dom < 0 || pp < 0) {
    fprintf(stderr, "raw_reader: cannot join domain %d\n", domain);
    return 1;
  }
  const dds_entity_t topic = dds_create_topic(pp, desc, topic_name, NULL, NULL);
  if (writer_mode) {
    dds_qos_t* wq = dds_create_qos();
    dds_qset_reliability(wq, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_history(wq, DDS_HISTORY_KEEP_LAST, 1);
    dds_qset_durability(wq, DDS_DURABILITY_TRANSIENT_LOCAL);
    const dds_entity_t w = dds_create_writer(pp, topic, wq, NULL);
    dds_delete_qos(wq);
    if (topic < 0 || w < 0) {
      fprintf(stderr, "raw_reader: cannot create the writer\n");
      return 1;
    }
    pipekit_msgs_msg_dds__LocalisedObject_ items[3];
    memset(items, 0, sizeof items);
    for (int i = 0; i < 3; ++i) {
      items[i].detection.label = "";
      items[i].reason = "";
    }
    for (int n = 2; n <= 3; ++n) {
      pipekit_msgs_msg_dds__LocalisedObjects_ m;
      memset(&m, 0, sizeof m);
      m.header.stamp.nanosec = (uint32_t)(4 + n);
      m.header.frame_id = "base";
      m.x_bc.orientation.w = 1.0;
      m.items._buffer = items;
      m.items._length = m.items._maximum = (uint32_t)n;
      m.items._release = false;
      if (dds_write(w, &m) != DDS_RETCODE_OK) return 1;
    }
    printf("written\n");
    fflush(stdout);
    dds_sleepfor(DDS_SECS(count));
    dds_delete(dom);
    return 0;
  }
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  const dds_entity_t reader = dds_create_reader(pp, topic, qos, NULL);
  const dds_entity_t raw = dds_create_reader(pp, topic, qos, NULL);
  dds_delete_qos(qos);
  if (topic < 0 || reader < 0 || raw < 0) {
    fprintf(stderr, "raw_reader: cannot create the readers\n");
    return 1;
  }
  printf("ready\n");
  fflush(stdout);
  const dds_entity_t ws = dds_create_waitset(pp);
  const dds_entity_t rc = dds_create_readcondition(reader, DDS_ANY_STATE);
  dds_waitset_attach(ws, rc, 0);
  int got = 0;
  int raw_got = 0;
  const dds_time_t deadline = dds_time() + DDS_SECS(20);
  while ((got < count || raw_got < count) && dds_time() < deadline) {
    dds_waitset_wait(ws, NULL, 0, DDS_MSECS(20));
    void* samples[1] = {NULL};
    dds_sample_info_t info;
    while (got < count && dds_take(reader, samples, &info, 1, 1) == 1) {
      if (info.valid_data) {
        print_sample(kind, samples[0]);
        ++got;
      }
      dds_return_loan(reader, samples, 1);
      samples[0] = NULL;
    }
    struct ddsi_serdata* sd = NULL;
    while (raw_got < count && dds_takecdr(raw, &sd, 1, &info, 0) == 1) {
      if (info.valid_data) {
        if (raw_got == 0) {
          unsigned char encap[4];
          ddsi_serdata_to_ser(sd, 0, 4, encap);
          printf("encapsulation %02x %02x %02x %02x\n", encap[0], encap[1], encap[2], encap[3]);
        }
        ++raw_got;
      }
      ddsi_serdata_unref(sd);
      sd = NULL;
    }
  }
  printf("done %d %d\n", got, raw_got);
  dds_delete(dom);
  return got == count && raw_got == count ? 0 : 1;
}
