# stack_usage.awk - worst-case stack from GCC's -fcallgraph-info=su files.
#   awk -v root=reset_handler -v indirect="f g h" -v irq="handler" -f stack_usage.awk *.ci
# Frame sizes come from the nodes, calls from the edges; an indirect call
# costs the worst of the functions named in `indirect` (the targets of the
# code's function pointers), and the interrupt handlers in `irq` may come
# on top.  Prints the bound and its call chain; fails on recursion or on a
# dynamic frame.
/^node:/ {
    t = $0; sub(/.*title: "/, "", t); sub(/".*/, "", t)
    l = $0; sub(/.*label: "/, "", l)
    n = split(l, part, /\\n/)
    bytes = 0
    for (i = 1; i <= n; i++)
        if (part[i] ~ /bytes/) {
            bytes = part[i] + 0
            if (part[i] ~ /dynamic/ && part[i] !~ /bounded/) dynamic[t] = 1
        }
    frame[t] = bytes
    # a static function's title carries its file; index by bare name too
    b = t; sub(/.*:/, "", b); bare[b] = t
}
/^edge:/ {
    s = $0; sub(/.*sourcename: "/, "", s); sub(/".*/, "", s)
    d = $0; sub(/.*targetname: "/, "", d); sub(/".*/, "", d)
    ncall[s]++; call[s, ncall[s]] = d
}
function name(f) { return (f in frame) ? f : ((f in bare) ? bare[f] : f) }
function worst(f,    i, c, w, best, bc) {
    f = name(f)
    if (f in memo) return memo[f]
    if (onpath[f]) { print "stack_usage: recursion through " f; bad = 1; return 0 }
    if (dynamic[f]) { print "stack_usage: dynamic frame in " f; bad = 1 }
    onpath[f] = 1
    best = 0; bc = ""
    for (i = 1; i <= ncall[f]; i++) {
        c = call[f, i]
        if (c == "__indirect_call") { w = worst_indirect(); c = "(indirect) " via }
        else w = worst(c)
        if (w > best) { best = w; bc = c }
    }
    onpath[f] = 0
    chain[f] = bc
    memo[f] = frame[f] + best
    return memo[f]
}
function worst_indirect(    k, n, t, w, m) {
    n = split(indirect, t, " "); m = 0
    for (k = 1; k <= n; k++) { w = worst(t[k]); if (w > m) { m = w; via = t[k] } }
    return m
}
END {
    total = worst(root)
    path = root; f = name(root)
    while (chain[f] != "") { path = path " > " chain[f]; g = chain[f]; sub(/^\(indirect\) /, "", g); f = name(g) }
    n = split(irq, h, " "); extra = 0
    for (k = 1; k <= n; k++) { w = worst(h[k]); if (w > extra) extra = w }
    printf "worst-case stack %d bytes (%d from %s, %d for interrupts)\n", total + extra, total, root, extra
    print "  " path
    exit bad
}
