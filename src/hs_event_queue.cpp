/* ----------------------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

#include "hs_event_queue.h"

#include <algorithm>
#include <cmath>

namespace HardSphere {

void EventQueue::reset(int n, double t, double w)
{
  int nb = 64;
  while (nb < 4 * n) nb *= 2;
  mask_ = nb - 1;
  bk_.assign(nb, Bucket{-1, 0, 0});
  it_.assign(n, Item{1e300, -1, -1, NONE});
  far_head_ = -1;
  nring_ = 0;
  t0_ = t;
  cur_ = 0;
  w_ = w > 0.0 ? w : 1.0;
  inv_w_ = 1.0 / w_;
  far_min_ = 1e300;
  for (int i = n - 1; i >= 0; i--) link(i);
}

double EventQueue::memory_bytes() const
{
  return static_cast<double>(it_.capacity() * sizeof(Item) + bk_.capacity() * sizeof(Bucket));
}

void EventQueue::link(int i)
{
  const int64_t d = day(it_[i].key);
  int &head = d < 0 ? far_head_ : bk_[d & mask_].head;
  if (d < 0) {
    it_[i].where = FAR;
    far_min_ = std::min(far_min_, it_[i].key);
  } else {
    const int b = static_cast<int>(d & mask_);
    it_[i].where = b;
    bk_[b].count++;
    nring_++;
    if (bk_[b].sorted) {
      // an ordered day: the item goes to its place
      int p = -1, q = head;
      while (q >= 0 && (it_[q].key < it_[i].key || (it_[q].key == it_[i].key && q < i))) {
        p = q;
        q = it_[q].next;
      }
      it_[i].prev = p;
      it_[i].next = q;
      if (q >= 0) it_[q].prev = i;
      (p >= 0 ? it_[p].next : head) = i;
      return;
    }
  }
  it_[i].prev = -1;
  it_[i].next = head;
  if (head >= 0) it_[head].prev = i;
  head = i;
}

// A crowded day whose keys are all the same (or nearly): its list is put in order once, and
// from then on its first item is the earliest (without it every event of a burst of n spheres
// meeting at one instant would scan the n of them).
void EventQueue::order_day(int b)
{
  std::vector<int> items;
  items.reserve(bk_[b].count);
  for (int i = bk_[b].head; i >= 0; i = it_[i].next) items.push_back(i);
  std::sort(items.begin(), items.end(), [&](int a, int c) {
    return it_[a].key < it_[c].key || (it_[a].key == it_[c].key && a < c);
  });
  int p = -1;
  for (int i : items) {
    it_[i].prev = p;
    it_[i].next = -1;
    (p >= 0 ? it_[p].next : bk_[b].head) = i;
    p = i;
  }
  bk_[b].sorted = 1;
}

void EventQueue::unlink(int i)
{
  const int b = it_[i].where;
  if (b == NONE) return;
  int &head = b == FAR ? far_head_ : bk_[b].head;
  if (it_[i].prev >= 0)
    it_[it_[i].prev].next = it_[i].next;
  else
    head = it_[i].next;
  if (it_[i].next >= 0) it_[it_[i].next].prev = it_[i].prev;
  if (b != FAR) {
    bk_[b].count--;
    nring_--;
    if (bk_[b].count == 0) bk_[b].sorted = 0;
  }
  it_[i].where = NONE;
}

void EventQueue::update(int i, double key)
{
  const int64_t d = day(key);
  const int b = d < 0 ? FAR : static_cast<int>(d & mask_);
  it_[i].key = key;
  if (b == it_[i].where && (b == FAR || !bk_[b].sorted)) {    // the same day, or the far list
    if (b == FAR) far_min_ = std::min(far_min_, key);
    return;
  }
  unlink(i);
  link(i);
}

// The far items that the ring now reaches are filed in it; far_min_ becomes exact.
void EventQueue::migrate()
{
  migrations_++;
  far_min_ = 1e300;
  int i = far_head_;
  while (i >= 0) {
    const int nx = it_[i].next;
    if (day(it_[i].key) >= 0) {
      unlink(i);
      link(i);
    } else
      far_min_ = std::min(far_min_, it_[i].key);
    i = nx;
  }
}

int EventQueue::front()
{
  for (;;) {
    if (nring_ == 0) {
      // the ring is empty: the current day jumps to the earliest far item's
      if (far_head_ < 0) return -1;
      double m = 1e300;
      for (int i = far_head_; i >= 0; i = it_[i].next) m = std::min(m, it_[i].key);
      if (!(m < 1e300)) return -1;    // nothing will ever happen
      // days counted afresh from the earliest key (the ring is empty): day numbers stay small
      t0_ = m;
      cur_ = 0;
      migrate();
      continue;
    }
    // far items may be due today (far_min_ is a lower bound of their keys)
    if ((far_min_ - t0_) * inv_w_ < static_cast<double>(cur_ + 1)) migrate();
    const int b = static_cast<int>(cur_ & mask_);
    if (bk_[b].count == 0) {
      cur_++;
      continue;
    }
    if (bk_[b].sorted) return bk_[b].head;
    int best = bk_[b].head;
    for (int i = it_[best].next; i >= 0; i = it_[i].next)
      if (it_[i].key < it_[best].key || (it_[i].key == it_[best].key && i < best)) best = i;
    if (bk_[b].count > LONG_DAY) {
      // a crowded day (a burst of events, as in a collapsing cluster): days short enough to
      // spread its keys, unless they are all the same
      double hi = it_[best].key;
      for (int i = bk_[b].head; i >= 0; i = it_[i].next) hi = std::max(hi, it_[i].key);
      const double span = hi - it_[best].key;
      if (span > 1e-12 * (std::fabs(hi) + w_)) {
        set_width(std::max(span / LONG_DAY, w_ / 1024.0));
        continue;
      }
      order_day(b);
      return bk_[b].head;
    }
    return best;
  }
}

void EventQueue::set_width(double w)
{
  if (!(w > 0.0) || w == w_) return;
  // the current day becomes the day of the earliest key under the new width
  const int n = size();
  double m = 1e300;
  for (int i = 0; i < n; i++) m = std::min(m, it_[i].key);
  for (int i = 0; i < n; i++) unlink(i);
  for (Bucket &b : bk_) b.sorted = 0;
  w_ = w;
  inv_w_ = 1.0 / w;
  if (m < 1e300) t0_ = m;    // days counted afresh from the earliest key
  cur_ = 0;
  far_min_ = 1e300;
  for (int i = n - 1; i >= 0; i--) link(i);
}

}    // namespace HardSphere
