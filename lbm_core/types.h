#pragma once
// Small value types shared by all of lbm_core: cell kinds, box faces, fields, errors.

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace lbfs {

struct Int3 {
  int x = 0, y = 0, z = 0;
  int &operator[](int d) { return d == 0 ? x : (d == 1 ? y : z); }
  int operator[](int d) const { return d == 0 ? x : (d == 1 ? y : z); }
  bool operator==(const Int3 &o) const { return x == o.x && y == o.y && z == o.z; }
  long long volume() const { return static_cast<long long>(x) * y * z; }
};

// Kind of a cell: the low byte of a cell's flag word. Values 0..15 are reserved for lbm_core;
// coupling code may define its own solid kinds at >= kUserSolid (they are treated like
// kMovingSolid: Ladd bounce-back against the per-node solid velocity).
enum CellType : std::uint8_t {
  kGas = 0,
  kLiquid = 1,
  kInterface = 2,
  kNoSlipWall = 3,    // resting bounce-back (box faces, static obstacles)
  kFreeSlipWall = 4,  // specular reflection (box faces only)
  kObstacle = 5,      // static bounce-back solid inside the box
  kMovingSolid = 6,   // bounce-back with the Ladd term from Block::solid_velocity
  kUserSolid = 16,
};

inline bool is_fluid(std::uint8_t t) { return t == kLiquid || t == kInterface; }
inline bool is_solid(std::uint8_t t) { return t >= kNoSlipWall; }
inline bool is_moving_solid(std::uint8_t t) { return t == kMovingSolid || t >= kUserSolid; }

// High-byte state bits of the flag word (free-surface bookkeeping, internal to the stepper).
namespace state {
constexpr std::uint16_t kNoGasNb = 0x0100;     // interface cell without gas neighbour
constexpr std::uint16_t kNoLiquidNb = 0x0200;  // interface cell without liquid neighbour
constexpr std::uint16_t kToLiquid = 0x0400;    // interface cell converting to liquid
constexpr std::uint16_t kToGas = 0x0800;       // interface cell converting to gas
constexpr std::uint16_t kNewFromGas = 0x1000;  // new interface cell that was gas
constexpr std::uint16_t kNewFromLiquid = 0x2000;
constexpr std::uint16_t kAll = 0xFF00;
}    // namespace state

// Storage type of the PDFs (Block::set_pdf_precision): double, or float holding f_i - w_i.
enum class PdfPrecision : std::uint8_t { kDouble, kFloat };

enum class FaceType { kPeriodic, kNoSlip, kFreeSlip };

// Box faces in the order -x, +x, -y, +y, -z, +z.
enum Face { kXm = 0, kXp, kYm, kYp, kZm, kZp };

struct DomainSpec {
  Int3 size;                                  // global number of cells
  std::array<FaceType, 6> faces{};            // default: all periodic
  bool periodic(int d) const { return faces[2 * d] == FaceType::kPeriodic; }
};

// Per-cell fields that the halo exchange knows how to move.
enum class Field {
  kPdf,           // the current PDF grid (19 values, double or float: Block::pdf_precision)
  kFlags,         // uint16 flag word
  kFill,          // fill level phi
  kMass,          // interface mass m
  kMacro,         // rho, ux, uy, uz of interface cells (written by the stream-collide kernel)
  kExcess,        // excess mass per unit weight of converted cells + their normal (4 doubles)
  kNodeForce,     // external per-node force (3 doubles)
  kSolidVelocity, // velocity of moving-solid nodes (3 doubles)
  kSolidForce,    // momentum-exchange force accumulated on solid nodes (3 doubles)
};

// Bad input or unusable state: the message names what is wrong.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The run became unstable (non-finite value or velocity over the limit).
class UnstableError : public Error {
 public:
  UnstableError(const std::string &msg, Int3 cell) : Error(msg), cell_(cell) {}
  Int3 cell() const { return cell_; }

 private:
  Int3 cell_;
};

}    // namespace lbfs
