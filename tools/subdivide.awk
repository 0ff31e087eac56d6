# subdivide.awk - 1:4 midpoint subdivision of a triangle OFF (tools/bench_scale.sh),
# each new vertex moved by up to J (default 0.05) of its edge's length on
# each axis, as a scanner's noise; SEED seeds it (awk -v SEED=2 -f ...)
BEGIN { if (J == "") J = 0.05; if (SEED == "") SEED = 1; srand(SEED); st = 0; vi = 0; fi = 0 }
/^#/ || NF == 0 { next }
st == 0 { if ($1 ~ /^OFF/) { if (NF >= 4) { nv = $2; nf = $3; st = 2 } else st = 1; next } }
st == 1 { nv = $1; nf = $2; st = 2; next }
st == 2 { x[vi] = $1; y[vi] = $2; z[vi] = $3; vi++; if (vi == nv) st = 3; next }
st == 3 { if ($1 != 3) { print "not a triangle" > "/dev/stderr"; exit 1 }
          fa[fi] = $2; fb[fi] = $3; fc[fi] = $4; fi++; next }
function mid(a, b,   k, l, dx, dy, dz) {
    k = a < b ? a "_" b : b "_" a
    if (k in M) return M[k]
    dx = x[a] - x[b]; dy = y[a] - y[b]; dz = z[a] - z[b]; l = sqrt(dx*dx + dy*dy + dz*dz)
    x[vi] = (x[a] + x[b]) / 2 + (2 * rand() - 1) * J * l
    y[vi] = (y[a] + y[b]) / 2 + (2 * rand() - 1) * J * l
    z[vi] = (z[a] + z[b]) / 2 + (2 * rand() - 1) * J * l
    M[k] = vi; return vi++
}
END {
    n = 0
    for (f = 0; f < fi; f++) {
        a = fa[f]; b = fb[f]; c = fc[f]
        ab = mid(a, b); bc = mid(b, c); ca = mid(c, a)
        F[n++] = a " " ab " " ca; F[n++] = ab " " b " " bc; F[n++] = ca " " bc " " c; F[n++] = ab " " bc " " ca
    }
    print "OFF"; print vi, n, 0
    for (v = 0; v < vi; v++) printf "%.9g %.9g %.9g\n", x[v], y[v], z[v]
    for (f = 0; f < n; f++) print "3", F[f]
}
