#pragma once
// A per-cell field that holds values only for some rows (y, z) of a block: the interface
// moments and excess (interface cells, a few per cent of the rows), the moving-solid velocities
// and MovingSpheres' cell owners. Component k of cell c is get(k, c); a row that is not held
// reads the field's empty value (0 for the doubles). Rows are ncomp x row_len values in a pool,
// found through a per-row slot (4 bytes per row, not per cell); freed slots are reused, so the
// pool is as large as the most rows held at once.
//
// Writes: ref() into a held row (any thread), at()/set() serially (they may allocate a row,
// which moves the pool). Which rows are held: hold_rows() (a mask, before a parallel sweep that
// writes), release_if_empty() (a row of empty values reads the same when not held).

#include "types.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace lbfs {

template <class T> class BasicRowField {
 public:
  explicit BasicRowField(T empty = T{}) : empty_(empty) {}
  // ncomp components per cell, rows of row_len cells, nrows rows (cell c is in row c / row_len).
  void init(int ncomp, std::size_t row_len, std::size_t nrows)
  {
    ncomp_ = ncomp;
    len_ = row_len;
    // c / len as a multiply and shift: exact for c < 2^32 and len <= 2^16 (the error of the
    // rounded reciprocal stays below 2^-16 <= 1/len); other blocks divide.
    fast_ = row_len <= (std::size_t(1) << 16) && nrows * row_len < (std::size_t(1) << 32);
    inv_ = (std::uint64_t(1) << 48) / row_len + 1;
    slot_.assign(nrows, -1);
    pool_.clear();
    free_.clear();
  }
  bool enabled() const { return ncomp_ > 0; }
  int ncomp() const { return ncomp_; }
  std::size_t row_len() const { return len_; }
  std::size_t nrows() const { return slot_.size(); }
  bool held(std::size_t row) const { return slot_[row] >= 0; }
  std::size_t row_of(std::size_t c) const
  {
    if (!fast_) return c / len_;
    __extension__ typedef unsigned __int128 u128;
    return static_cast<std::size_t>((static_cast<u128>(c) * inv_) >> 48);
  }

  T get(int k, std::size_t c) const
  {
    const std::size_t r = row_of(c);
    const std::int32_t s = slot_[r];
    return s < 0 ? empty_ : pool_[(static_cast<std::size_t>(s) * ncomp_ + k) * len_ + (c - r * len_)];
  }
  // Element of a held row (thread-safe); throws if the row is not held (a caller bug).
  T &ref(int k, std::size_t c)
  {
    const std::size_t r = row_of(c);
    const std::int32_t s = slot_[r];
    if (s < 0) not_held(c);
    return pool_[(static_cast<std::size_t>(s) * ncomp_ + k) * len_ + (c - r * len_)];
  }
  // All components of cell c of a held row (one lookup): component k at [k * row_len()].
  T *ref_cell(std::size_t c) { return &ref(0, c); }
  // Element, its row allocated (all empty) first if needed. Serial callers only.
  T &at(int k, std::size_t c)
  {
    const std::size_t r = row_of(c);
    if (slot_[r] < 0) allocate(r);
    return pool_[(static_cast<std::size_t>(slot_[r]) * ncomp_ + k) * len_ + (c - r * len_)];
  }
  // at() = v, but the empty value into a row not held allocates nothing (it reads so already).
  void set(int k, std::size_t c, T v)
  {
    if (!(v == empty_) || slot_[row_of(c)] >= 0) at(k, c) = v;
  }

  // Holds exactly the rows r with keep[r] != 0: the others are released (values dropped), new
  // ones start empty. Serial.
  void hold_rows(const unsigned char *keep)
  {
    for (std::size_t r = 0; r < slot_.size(); ++r) {
      if (keep[r] && slot_[r] < 0)
        allocate(r);
      else if (!keep[r] && slot_[r] >= 0)
        release(r);
    }
  }
  // Releases row r if it is held and all its values are empty (it reads the same). Serial.
  void release_if_empty(std::size_t r)
  {
    if (slot_[r] < 0) return;
    const std::size_t w = static_cast<std::size_t>(ncomp_) * len_;
    const T *p = &pool_[static_cast<std::size_t>(slot_[r]) * w];
    for (std::size_t i = 0; i < w; ++i)
      if (!(p[i] == empty_)) return;
    release(r);
  }
  std::size_t rows_held() const
  {
    return enabled() ? pool_.size() / (static_cast<std::size_t>(ncomp_) * len_) - free_.size() : 0;
  }
  std::size_t bytes() const
  {
    return slot_.capacity() * sizeof(std::int32_t) + pool_.capacity() * sizeof(T) +
           free_.capacity() * sizeof(std::int32_t);
  }

 private:
  void allocate(std::size_t r)
  {
    const std::size_t w = static_cast<std::size_t>(ncomp_) * len_;
    std::int32_t s;
    if (!free_.empty()) {
      s = free_.back();
      free_.pop_back();
      std::fill_n(pool_.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(s) * w), w, empty_);
    } else {
      s = static_cast<std::int32_t>(pool_.size() / w);
      pool_.resize(pool_.size() + w, empty_);
    }
    slot_[r] = s;
  }
  void release(std::size_t r)
  {
    free_.push_back(slot_[r]);
    slot_[r] = -1;
  }
  [[noreturn]] void not_held(std::size_t c) const
  {
    throw Error("lbfs::RowField: write to cell " + std::to_string(c) + " of row " +
                std::to_string(row_of(c)) + ", which is not held (hold_rows missed it)");
  }

  T empty_;
  int ncomp_ = 0;
  std::size_t len_ = 1;
  bool fast_ = false;
  std::uint64_t inv_ = 0;
  std::vector<std::int32_t> slot_;    // per row: its place in pool_, -1 if not held
  std::vector<T> pool_;               // held rows: ncomp x len values each
  std::vector<std::int32_t> free_;    // released places of pool_
};

using RowField = BasicRowField<double>;

}    // namespace lbfs
