#!/bin/sh
# Runs inside the VM (busybox sh): loads the CAN modules, brings up vcan0 and runs every CAN
# scenario with the servo simulator and the controller as separate processes plus candump.
# Both programs run on bus-paced virtual time (firmware_sim/include/bmds/firmware_sim/
# bus_paced.hpp): what is checked is the protocol through a real kernel's CAN stack and the
# fault reactions, none of it how fast this emulated guest happens to run on a busy host.
# Exit status: the number of failed scenarios.
failures=0
echo "guest: kernel $(uname -r)"
for m in $(cat /modules.list); do
  insmod "/lib/modules/$m" || { echo "guest: insmod $m failed"; exit 100; }
done
ip link add dev vcan0 type vcan || exit 101
ip link set dev vcan0 mtu 72 || exit 102   # CAN FD frames
ip link set dev vcan0 up || exit 103
echo "guest: vcan0 up: $(cat /sys/class/net/vcan0/mtu) byte MTU"

START=0.6,0.5,1.1,0.8,-0.2,0.3
TARGET=-0.4,0.8,0.9,1.1,0.3,0.5

# Waits until FILE holds PATTERN (at most 60 s; the first try with no wait).
wait_for() {
  tries=0
  until grep -q "$2" "$1" 2>/dev/null; do
    tries=$((tries + 1))
    [ $tries -le 1200 ] || { echo "guest: '$2' never appeared in $1"; return 1; }
    "$3" > /dev/null 2>&1
    sleep 0.05
  done
}
probe() { cansend vcan0 7FF#00; }   # an identifier outside the protocol
nothing() { :; }

# run NAME SYNCS CHECK-ARGS -- CONTROLLER-ARGS -- SERVO-ARGS: one run; sets $rc (controller)
# and $check (trace check: the trace must hold all SYNCS cycles, numbered without a gap).
run() {
  name=$1
  rc=""
  check=""
  syncs=$2
  shift 2
  chk=""
  while [ "$1" != "--" ]; do chk="$chk $1"; shift; done
  shift
  ctl=""
  while [ "$1" != "--" ]; do ctl="$ctl $1"; shift; done
  shift
  # A large receive buffer (SO_RCVBUFFORCE): the default one drops frames in bursts.
  candump -r 8388608 -L vcan0 > "/tmp/$name.log" &
  dump=$!
  wait_for "/tmp/$name.log" " 7FF#" probe || return 1   # candump is listening
  bmds_servo_sim --iface vcan0 --clock paced --start $START "$@" > "/tmp/$name.servo" 2>&1 &
  servo=$!
  wait_for "/tmp/$name.servo" "servo sim: ready" nothing || return 1
  t0=$(cut -d' ' -f1 /proc/uptime)
  bmds_can_controller --iface vcan0 --clock paced --target $TARGET $ctl
  rc=$?
  t1=$(cut -d' ' -f1 /proc/uptime)
  wait $servo
  cansend vcan0 7FF#FF   # the end marker: candump has logged everything before it
  wait_for "/tmp/$name.log" " 7FF#FF" nothing
  kill $dump
  wait $dump 2>/dev/null
  cat "/tmp/$name.servo"
  echo "guest: $name: $t0 -> $t1 s uptime; candump lines $(wc -l < /tmp/$name.log); first:"
  head -3 "/tmp/$name.log"
  bmds_trace_check --log "/tmp/$name.log" --min-cycles "$syncs" $chk
  check=$?
}

scenario() {  # as run(): the controller and the trace check must both succeed
  name=$1
  if run "$@" && [ $rc -eq 0 ] && [ $check -eq 0 ]; then
    echo "SCENARIO $name: PASS"
  else
    echo "SCENARIO $name: FAIL (controller ${rc:-?}, trace check ${check:-?})"
    failures=$((failures + 1))
  fi
}

control() {  # as run(): both checks must fail (exit 1), which shows that they can
  name=$1
  if run "$@" && [ $rc -eq 1 ] && [ $check -eq 1 ]; then
    echo "SCENARIO $name: PASS (both checks failed, as they must)"
  else
    echo "SCENARIO $name: FAIL (a check passed that must fail: controller ${rc:-?}, trace check ${check:-?})"
    failures=$((failures + 1))
  fi
}

# Virtual time, 1 ms period: SYNC number n at (n - 1) ms, so a run of S seconds has 1000 S + 1.
# 1. The closed loop converges over a real kernel CAN stack, also after a push of joint 1.
scenario converge 5001 -- --duration-s 5 --tolerance-rad 0.001 --gain 3 -- --duration-s 5 \
  --push 1,1.2,0.1
# 2. The servos die at 1.5 s: the controller detects stale feedback within a few cycles and
#    stops.
scenario silent 2501 -- --duration-s 2.5 --expect-fault stale --fault-after-s 1.5 \
  --fault-before-s 1.6 -- --duration-s 2.5 --silent-after-s 1.5
# 3. One FEEDBACK payload corrupted on its way at 1.5 s (CAN CRC intact): checksum error, stop.
#    The trace must hold exactly that one bad frame.
scenario corrupt 2501 --expect-bad-checksums 1 -- --duration-s 2.5 --expect-fault checksum \
  --fault-after-s 1.5 --fault-before-s 1.6 -- --duration-s 2.5 --corrupt-at-s 1.5
# 4. Control: nothing injected, yet a fault and a bad frame expected. Both checks must fail.
control no-fault 1001 --expect-bad-checksums 1 -- --duration-s 1 --expect-fault stale -- \
  --duration-s 1

exit $failures
