' VF2LINK — vf2 robot program, communication task (vf2 line protocol v1.1, drivers/denso/PROTOCOL.md).
'
' Runs on the DENSO robot controller. Reads frames from the RS-232C port (#1) with LINEINPUT, checks
' them strictly (start, length, checksum, separators, fields), and
'   $J  queues an absolute joint target for VF2MOT (ring of VF2_DEPTH; when full the newest target
'       replaces the newest queued one); refused with $E 0F000001 outside the joint range
'   $Q  answers $S with the measured joints (CURJNT) and the status flags
'   $H  asks VF2MOT to hold (stop, drop the queue), answers $A
'   $V  sets the external speed override (EXTSPEED), answers $A
'   $P  (v1.1) answers $C with the controller's own flange pose (CURPOS, tool 0, base frame)
' Malformed frames are dropped without a reply (the host's reply timeout covers them). Pending error
' and watchdog reports go out as $E after the next frame handled.
'
' Port (controller communication settings of the RS-232C port): 8 data bits, no parity, 1 stop bit,
' no flow control, delimiter CR, baud = robot_link.baud (RC5 option board: at most 38400).
'
' NOT VERIFIED ON A CONTROLLER: written from the PAC language reference; check it on site as
' drivers/denso/README.md "On-site checks" describes.

#include "VF2DEF.h"

PROGRAM VF2LINK
  DEFSTR ln, body, t, reply
  DEFINT n, k, seq, sum, pct, ok, slot
  DEFDBL deg(6)
  DEFPOS here

  G_HEAD = 0 : G_TAIL = 0 : G_HOLD = 0 : G_FULL = 0 : G_MOVING = 0
  G_ERROR = 0 : G_ERRPEND = 0 : G_STARTED = 0 : G_WDPEND = 0 : G_BADFRAMES = 0
  G_LASTSEQ = 0 : G_LASTRX = TIMER

  FLUSH #1                      ' drop whatever arrived before we started
  RUN VF2MOT                    ' motion task, also the watchdog

  DO
    LINEINPUT #1, ln            ' waits for CR; ln holds the frame without the CR
    GOSUB *CheckFrame           ' sets ok, t, seq
    IF ok = 0 THEN
      G_BADFRAMES = G_BADFRAMES + 1

    ELSEIF t = "J" AND n = VF2_LEN_J THEN
      ' six ±ddd.ddd fields at columns 10, 19, 28, 37, 46, 55
      FOR k = 1 TO 6
        deg(k) = VAL(MID$(ln, 10 + (k - 1) * 9, 8))
      NEXT k
      GOSUB *Heard
      G_LASTSEQ = seq
      IF G_ERROR <> 0 THEN
        ' ignored until the error is cleared on the pendant
      ELSEIF deg(1) < J1_MIN OR deg(1) > J1_MAX OR deg(2) < J2_MIN OR deg(2) > J2_MAX OR deg(3) < J3_MIN OR deg(3) > J3_MAX OR deg(4) < J4_MIN OR deg(4) > J4_MAX OR deg(5) < J5_MIN OR deg(5) > J5_MAX OR deg(6) < J6_MIN OR deg(6) > J6_MAX THEN
        reply = "E," + RIGHT$("0000" + STR$(seq), 5) + "," + RIGHT$("0000000" + HEX$(CODE_RANGE), 8)
        GOSUB *SendFrame
      ELSE
        IF G_HOLD <> 0 THEN G_HOLD = 0          ' a new target ends a hold
        IF G_TAIL - G_HEAD >= VF2_DEPTH THEN
          slot = (G_TAIL - 1) MOD VF2_DEPTH     ' full: replace the newest queued target
          LETJ J[10 + slot] = J(deg(1), deg(2), deg(3), deg(4), deg(5), deg(6))
          G_FULL = 1
        ELSE
          slot = G_TAIL MOD VF2_DEPTH
          LETJ J[10 + slot] = J(deg(1), deg(2), deg(3), deg(4), deg(5), deg(6))
          G_TAIL = G_TAIL + 1
          G_FULL = 0
        END IF
      END IF

    ELSEIF t = "Q" AND n = VF2_LEN_Q THEN
      GOSUB *Heard
      GOSUB *SendState

    ELSEIF t = "H" AND n = VF2_LEN_H THEN
      GOSUB *Heard
      G_HOLD = 1 : G_FULL = 0                   ' VF2MOT stops and drops the queue
      reply = "A," + RIGHT$("0000" + STR$(seq), 5)
      GOSUB *SendFrame

    ELSEIF t = "V" AND n = VF2_LEN_V AND MID$(ln, 9, 1) = "," THEN
      pct = VAL(MID$(ln, 10, 3))
      IF pct >= 1 AND pct <= 100 THEN
        GOSUB *Heard
        EXTSPEED pct
        reply = "A," + RIGHT$("0000" + STR$(seq), 5)
        GOSUB *SendFrame
      ELSE
        G_BADFRAMES = G_BADFRAMES + 1
      END IF

    ELSEIF t = "P" AND n = VF2_LEN_P THEN
      GOSUB *Heard
      GOSUB *SendPose

    ELSE
      G_BADFRAMES = G_BADFRAMES + 1             ' known letter but wrong length, or unknown type
    END IF

    IF G_ERRPEND <> 0 THEN
      reply = "E," + RIGHT$("0000" + STR$(G_LASTSEQ), 5) + "," + RIGHT$("0000000" + HEX$(G_ERROR), 8)
      GOSUB *SendFrame
      G_ERRPEND = 0
    END IF
    IF G_WDPEND <> 0 THEN
      reply = "E," + RIGHT$("0000" + STR$(G_LASTSEQ), 5) + "," + RIGHT$("0000000" + HEX$(CODE_WATCHDOG), 8)
      GOSUB *SendFrame
      G_WDPEND = 0
    END IF
  LOOP
END

' Strict frame check: "$", type letter, ",", 5 digits, "*", 2 upper-case hex digits = XOR of the
' bytes between "$" and "*"; printable ASCII only.
*CheckFrame:
  ok = 0
  n = LEN(ln)
  IF n < VF2_LEN_Q THEN RETURN
  IF LEFT$(ln, 1) <> "$" OR MID$(ln, n - 2, 1) <> "*" OR MID$(ln, 3, 1) <> "," THEN RETURN
  body = MID$(ln, 2, n - 4)
  sum = 0
  FOR k = 1 TO LEN(body)
    IF ASC(MID$(body, k, 1)) < 32 OR ASC(MID$(body, k, 1)) > 126 THEN RETURN
    sum = sum XOR ASC(MID$(body, k, 1))
  NEXT k
  IF RIGHT$("0" + HEX$(sum), 2) <> RIGHT$(ln, 2) THEN RETURN
  FOR k = 4 TO 8
    IF MID$(ln, k, 1) < "0" OR MID$(ln, k, 1) > "9" THEN RETURN
  NEXT k
  seq = VAL(MID$(ln, 4, 5))
  t = MID$(ln, 2, 1)
  ok = 1
  RETURN

*Heard:
  G_LASTRX = TIMER
  G_STARTED = 1
  RETURN

' $S,<seq>,<j1..j6 as ±ddd.ddd>,<flags>
*SendState:
  reply = "S," + RIGHT$("0000" + STR$(seq), 5)
  FOR k = 1 TO 6
    slot = CINT(JOINT(k, CURJNT) * 1000)        ' millidegrees
    IF slot < 0 THEN
      reply = reply + ",-"
      slot = -slot
    ELSE
      reply = reply + ",+"
    END IF
    reply = reply + RIGHT$("00" + STR$(slot \ 1000), 3) + "." + RIGHT$("00" + STR$(slot MOD 1000), 3)
  NEXT k
  pct = 0
  IF (SYSSTATE AND &H0002) <> 0 THEN pct = pct OR FLG_SERVO    ' motor power on: CHECK the bit on site
  IF (SYSSTATE AND &H0008) <> 0 THEN pct = pct OR FLG_ESTOP    ' emergency stop: CHECK the bit on site
  IF G_MOVING <> 0 THEN pct = pct OR FLG_MOVING
  IF G_ERROR <> 0 THEN pct = pct OR FLG_ERROR
  IF G_HOLD <> 0 THEN pct = pct OR FLG_HOLDING
  IF G_FULL <> 0 THEN pct = pct OR FLG_FULL
  reply = reply + "," + RIGHT$("000" + HEX$(pct), 4)
  GOSUB *SendFrame
  RETURN

' $C,<seq>,<x y z as ±dddd.ddd mm>,<RX RY RZ as ±ddd.ddd deg> — CURPOS in tool 0 (the flange) and the
' base frame: what the controller itself computes from its joints. CHECK on site that TOOL 0 and WORK 0
' are active and that the RX/RY/RZ convention is the fixed-axis X-Y-Z one (PROTOCOL.md).
*SendPose:
  here = CURPOS
  reply = "C," + RIGHT$("0000" + STR$(seq), 5)
  deg(1) = POSX(here) : deg(2) = POSY(here) : deg(3) = POSZ(here)
  deg(4) = POSRX(here) : deg(5) = POSRY(here) : deg(6) = POSRZ(here)
  FOR k = 1 TO 6
    slot = CINT(deg(k) * 1000)                  ' micrometres (X Y Z) or millidegrees (RX RY RZ)
    IF slot < 0 THEN
      reply = reply + ",-"
      slot = -slot
    ELSE
      reply = reply + ",+"
    END IF
    IF k <= 3 THEN
      reply = reply + RIGHT$("000" + STR$(slot \ 1000), 4) + "." + RIGHT$("00" + STR$(slot MOD 1000), 3)
    ELSE
      reply = reply + RIGHT$("00" + STR$(slot \ 1000), 3) + "." + RIGHT$("00" + STR$(slot MOD 1000), 3)
    END IF
  NEXT k
  GOSUB *SendFrame
  RETURN

' Sends "$" + reply + "*HH"; PRINT appends the CR delimiter.
*SendFrame:
  sum = 0
  FOR k = 1 TO LEN(reply)
    sum = sum XOR ASC(MID$(reply, k, 1))
  NEXT k
  PRINT #1, "$" + reply + "*" + RIGHT$("0" + HEX$(sum), 2)
  RETURN
