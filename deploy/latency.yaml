# The DDS round-trip floor (bench/latency) as a two-process deployment:
#
#   build/bin/fzm launch deploy/latency.yaml
#   FZM_LATENCY_COUNT=1000 build/bin/fzm launch deploy/latency.yaml --domain 42
#
# `ping` measures and prints the table, then exits; it is required, so its
# exit stops `pong` and ends the launch (exit code 0 when ping succeeded).
# The format is documented in docs/launch.md.
name: latency
stop_grace_s: 2
processes:
  - name: pong
    command: fzm-bench-latency          # looked up beside fzm, then on PATH
    args: [--role, pong, --log-level, warn]
    required: false                     # its end alone does not stop the launch
    restart: {policy: on-failure, limit: 2, backoff_s: 0.5}
  - name: ping
    command: fzm-bench-latency
    args: [--role, ping, --count, "${FZM_LATENCY_COUNT:-10000}", --warmup, "${FZM_LATENCY_WARMUP:-1000}",
           --log-level, warn]
    restart: never                      # a failed measurement is reported, not retried
