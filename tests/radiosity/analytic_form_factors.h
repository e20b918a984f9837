#pragma once
// Closed-form form factors between finite areas (Howell's catalogue), for tests only.
#include <cmath>
#include <numbers>

namespace tessera::radiosity::testing {

// From a disk of radius r1 to a coaxial parallel disk of radius r2 facing it at distance h.
inline double coaxialDisks(double r1, double r2, double h) {
  const double R1 = r1 / h, R2 = r2 / h;
  const double X = 1.0 + (1.0 + R2 * R2) / (R1 * R1);
  return 0.5 * (X - std::sqrt(X * X - 4.0 * (R2 / R1) * (R2 / R1)));
}

// From a rectangle (common edge length l, other side w) to a perpendicular rectangle (common
// edge l, other side h) sharing that edge.
inline double perpendicularRectangles(double l, double w, double h) {
  const double H = h / l, W = w / l;
  const double H2 = H * H, W2 = W * W, S = H2 + W2;
  const double a = (1.0 + W2) * (1.0 + H2) / (1.0 + S);
  const double b = W2 * (1.0 + S) / ((1.0 + W2) * S);
  const double c = H2 * (1.0 + S) / ((1.0 + H2) * S);
  const double bracket = W * std::atan(1.0 / W) + H * std::atan(1.0 / H) -
                         std::sqrt(S) * std::atan(1.0 / std::sqrt(S)) +
                         0.25 * (std::log(a) + W2 * std::log(b) + H2 * std::log(c));
  return bracket / (std::numbers::pi * W);
}

// Between directly opposed parallel rectangles a x b at distance c.
inline double opposedRectangles(double a, double b, double c) {
  const double X = a / c, Y = b / c;
  const double X2 = X * X, Y2 = Y * Y;
  const double t = std::log(std::sqrt((1.0 + X2) * (1.0 + Y2) / (1.0 + X2 + Y2))) +
                   X * std::sqrt(1.0 + Y2) * std::atan(X / std::sqrt(1.0 + Y2)) +
                   Y * std::sqrt(1.0 + X2) * std::atan(Y / std::sqrt(1.0 + X2)) - X * std::atan(X) -
                   Y * std::atan(Y);
  return 2.0 * t / (std::numbers::pi * X * Y);
}

}  // namespace tessera::radiosity::testing
