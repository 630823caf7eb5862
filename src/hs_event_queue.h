/* -*- c++ -*- ----------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

// The event queue of the collision engine (LAMMPS-free): items 0..n-1 (spheres), each with one
// key (the time of its next event), the earliest first, ties by the lower item. A calendar
// queue (Brown 1988): the time line is cut into days of a fixed width, a ring of buckets holds
// the items of the next nb days (bucket d mod nb for day d, an unordered doubly linked list),
// and the items further ahead wait in one far list, taken into the ring when the current day
// reaches the earliest of them. Changing a key and finding the earliest item cost O(1) when a
// day holds about one item, against the log n sift of a binary heap, whose comparisons the
// processor cannot predict. The width follows the rate of events (set_width); the order of the
// items never depends on it.

#ifndef HS_EVENT_QUEUE_H
#define HS_EVENT_QUEUE_H

#include <cstdint>
#include <vector>

namespace HardSphere {

class EventQueue {
 public:
  // n items, every key at 'never' (1e300), days of width w from time t (at most the earliest
  // key that will be set).
  void reset(int n, double t, double w);
  // a new day width (every item is filed again; the order stays the same)
  void set_width(double w);
  double width() const { return w_; }
  void update(int i, double key);
  double key(int i) const { return it_[i].key; }
  // the earliest item and its key (1e300 when every key is 'never'); advances the current day
  int front();
  double front_key()
  {
    const int i = front();
    return i < 0 ? 1e300 : it_[i].key;
  }
  int size() const { return static_cast<int>(it_.size()); }
  int64_t migrations() const { return migrations_; }    // times the far list was taken in
  double memory_bytes() const;

 private:
  static constexpr int FAR = -1, NONE = -2;
  static constexpr int LONG_DAY = 64;    // a day with more items than this is cut finer
  // per item its key, list links and bucket (FAR or NONE), together in one cache line
  struct alignas(32) Item {
    double key;
    int next, prev, where;
  };
  // per bucket its first item (-1: empty), number of items, and whether it is kept in order
  // (a crowded day of ties)
  struct Bucket {
    int head, count, sorted;
  };
  std::vector<Item> it_;
  std::vector<Bucket> bk_;
  int far_head_ = -1, nring_ = 0;    // far list; items in the ring
  int64_t cur_ = 0;                  // the current day
  int mask_ = 0;                     // nb - 1
  double w_ = 1.0, inv_w_ = 1.0, t0_ = 0.0;
  double far_min_ = 1e300;    // a lower bound of the far keys (exact after a migration)
  int64_t migrations_ = 0;

  // the day of a key, or -1 when it lies beyond the ring (relative to the current day)
  int64_t day(double key) const
  {
    // days count from t0_; keys before the current day fall in it (an item is never due
    // before the earliest one), keys at or beyond the ring's last day go to the far list (-1)
    const double q = (key - t0_) * inv_w_;
    if (!(q < static_cast<double>(cur_ + mask_ + 1))) return -1;
    if (!(q >= static_cast<double>(cur_))) return cur_;
    return static_cast<int64_t>(q);
  }
  void link(int i);
  void unlink(int i);
  void migrate();
  void order_day(int b);
};

}    // namespace HardSphere

#endif
