#!/bin/sh
# Runs inside the VM (busybox sh): loads the CAN modules, brings up vcan0 and runs every CAN
# scenario with the servo simulator and the controller as separate processes plus candump.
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

scenario() {  # name, controller args..., servo args after --  (CHECK: extra trace-check args)
  name=$1
  shift
  ctl=""
  while [ "$1" != "--" ]; do ctl="$ctl $1"; shift; done
  shift
  # A large receive buffer (SO_RCVBUFFORCE): the default one drops frames in bursts.
  candump -r 8388608 -L vcan0 > "/tmp/$name.log" &
  dump=$!
  bmds_servo_sim --iface vcan0 --start $START "$@" > "/tmp/$name.servo" 2>&1 &
  servo=$!
  sleep 0.2
  t0=$(cut -d' ' -f1 /proc/uptime)
  bmds_can_controller --iface vcan0 --target $TARGET $ctl
  rc=$?
  t1=$(cut -d' ' -f1 /proc/uptime)
  wait $servo
  sleep 0.1
  kill $dump
  wait $dump 2>/dev/null
  cat "/tmp/$name.servo"
  echo "guest: $name: candump lines $(wc -l < /tmp/$name.log); first:"
  head -3 "/tmp/$name.log"
  bmds_trace_check --log "/tmp/$name.log" --min-cycles 300 $CHECK
  check=$?
  if [ $rc -eq 0 ] && [ $check -eq 0 ]; then
    echo "SCENARIO $name: PASS ($t0 -> $t1 s uptime)"
  else
    echo "SCENARIO $name: FAIL (controller $rc, trace check $check)"
    failures=$((failures + 1))
  fi
}

# The guest runs under software emulation on a shared host: about half of the 1 kHz cycles are
# missed, wake-ups come up to tens of ms late. Hence coarser polling, looser timeouts than on
# metal, a faster attractor, and a low bar for the number of SYNCs in a trace.
CHECK=""
CTL="--polls-per-cycle 2 --feedback-timeout-ms 250 --gain 3"
SRV="--tick-us 500 --watchdog-ms 500"
# 1. The closed loop converges over a real kernel CAN stack, also after a push of joint 1.
scenario converge $CTL --duration-s 5 --tolerance-rad 0.02 -- $SRV --duration-s 5.4 \
  --push 1,1.2,0.1
# 2. The servos die mid-run (1.5 s after their start, ~1.3 s controller time): the controller
#    detects stale feedback and stops.
scenario silent $CTL --duration-s 2.5 --expect-fault stale --fault-after-s 1.0 -- $SRV \
  --duration-s 2.9 --silent-after-s 1.5
# 3. One FEEDBACK payload corrupted on its way (CAN CRC intact): checksum error, stop. The
#    trace must hold exactly that one bad frame.
CHECK="--expect-bad-checksums 1"
scenario corrupt $CTL --duration-s 2.5 --expect-fault checksum --fault-after-s 1.0 -- $SRV \
  --duration-s 2.9 --corrupt-at-s 1.5

exit $failures
