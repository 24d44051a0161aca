/// Line-oriented front end of common/se3 for the scipy peer check
/// (check_scipy.py). One request per stdin line, one answer line on stdout:
///   E φ ϑ ψ          → the 9 entries of R = Rx(φ)·Ry(ϑ)·Rz(ψ), row-major
///   V r00 … r22      → φ ϑ ψ = vec_XYZ(R)
///   C a0 … a5 b0 … b5 → vec(T(a)·T(b))
/// Exit 2 on a malformed line.
#include <stdio.h>
#include <string.h>

#include "se3/se3.h"

static int read_n(const char *s, double *v, int n) {
  int used = 0;
  for (int i = 0; i < n; ++i) {
    if (sscanf(s, "%lf%n", &v[i], &used) != 1) return 0;
    s += used;
  }
  return 1;
}

static void print_n(const double *v, int n) {
  for (int i = 0; i < n; ++i) printf(i ? " %.17g" : "%.17g", v[i]);
  printf("\n");
}

int main(void) {
  char line[1024];
  while (fgets(line, sizeof line, stdin)) {
    double in[12], out[9], R[3][3];
    if (line[0] == '\n' || line[0] == '\0') continue;
    if (line[0] == 'E' && read_n(line + 1, in, 3)) {
      se3_rot_from_rpy(in, R);
      memcpy(out, R, sizeof R);
      print_n(out, 9);
    } else if (line[0] == 'V' && read_n(line + 1, in, 9)) {
      memcpy(R, in, sizeof R);
      se3_rpy_from_rot(R, out);
      print_n(out, 3);
    } else if (line[0] == 'C' && read_n(line + 1, in, 12)) {
      se3_pose_compose(in, in + 6, out);
      print_n(out, 6);
    } else {
      fprintf(stderr, "se3_peer_tool: malformed line: %s", line);
      return 2;
    }
  }
  return 0;
}
