/* -*- c++ -*- ----------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

// A list of trivially copyable entries that keeps its first N inside itself and moves to the
// heap only when it grows beyond them (LAMMPS-free). In an array of such lists (the neighbour
// lists of the collision engine), a list's size and its entries share the cache lines of its
// own slot: reaching another sphere's list is one memory access, not a header and then a
// separate block.

#ifndef HS_SMALL_LIST_H
#define HS_SMALL_LIST_H

#include <cstddef>
#include <cstring>
#include <type_traits>

namespace HardSphere {

template <class T, int N> class alignas(64) SmallList {
  static_assert(std::is_trivially_copyable<T>::value, "SmallList holds plain entries");

 public:
  SmallList() = default;
  SmallList(const SmallList &o) { assign(o); }
  SmallList(SmallList &&o) noexcept { take(o); }
  SmallList &operator=(const SmallList &o)
  {
    if (this != &o) {
      release();
      assign(o);
    }
    return *this;
  }
  SmallList &operator=(SmallList &&o) noexcept
  {
    if (this != &o) {
      release();
      take(o);
    }
    return *this;
  }
  ~SmallList() { release(); }

  size_t size() const { return static_cast<size_t>(size_); }
  bool empty() const { return size_ == 0; }
  size_t capacity() const { return static_cast<size_t>(heap_ ? cap_ : N); }
  bool on_heap() const { return heap_ != nullptr; }
  T *data() { return heap_ ? heap_ : inline_; }
  const T *data() const { return heap_ ? heap_ : inline_; }
  T &operator[](size_t k) { return data()[k]; }
  const T &operator[](size_t k) const { return data()[k]; }
  T *begin() { return data(); }
  T *end() { return data() + size_; }
  const T *begin() const { return data(); }
  const T *end() const { return data() + size_; }

  void push_back(const T &v)
  {
    if (size_ == static_cast<int>(capacity())) grow();
    data()[size_++] = v;
  }
  void pop_back() { size_--; }
  // empties the list; a list that had moved to the heap comes back inside (its block freed)
  void clear()
  {
    release();
    size_ = 0;
  }

 private:
  T *heap_ = nullptr;
  int size_ = 0, cap_ = 0;
  T inline_[N];

  void grow()
  {
    const int ncap = heap_ ? 2 * cap_ : 2 * N;
    T *block = new T[ncap];
    std::memcpy(static_cast<void *>(block), data(), sizeof(T) * size_);
    delete[] heap_;
    heap_ = block;
    cap_ = ncap;
  }
  void release()
  {
    delete[] heap_;
    heap_ = nullptr;
    cap_ = 0;
  }
  void assign(const SmallList &o)
  {
    size_ = o.size_;
    if (o.heap_) {
      cap_ = o.cap_;
      heap_ = new T[cap_];
    }
    std::memcpy(static_cast<void *>(data()), o.data(), sizeof(T) * size_);
  }
  void take(SmallList &o)
  {
    size_ = o.size_;
    if (o.heap_) {
      heap_ = o.heap_;
      cap_ = o.cap_;
      o.heap_ = nullptr;
      o.cap_ = 0;
    } else
      std::memcpy(static_cast<void *>(inline_), o.inline_, sizeof(T) * size_);
    o.size_ = 0;
  }
};

}    // namespace HardSphere

#endif
