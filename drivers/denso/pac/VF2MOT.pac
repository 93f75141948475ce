' VF2MOT — vf2 robot program, motion task (started by VF2LINK).
'
' Executes the queued targets in order as absolute joint moves (DRIVEA) at the external speed set
' by $V; carries out holds; and is the robot-side watchdog: when no valid frame has arrived for
' VF2_WATCHDOG_MS it holds the robot on its own — it does not need the line, the host or VF2LINK
' (which is waiting in LINEINPUT) — and leaves a $E 0F000002 report pending.
' A controller error during a move (e.g. &H84204051 "J1 command speed limit over") lands in the
' error handler: the code is kept in G_ERROR and reported by VF2LINK, the queue is dropped, and
' targets are ignored until the error is cleared on the pendant (G_ERROR = 0).
'
' NOT VERIFIED ON A CONTROLLER: see drivers/denso/README.md "On-site checks".

#include "VF2DEF.h"

PROGRAM VF2MOT
  DEFJNT target
  DEFINT slot

  ON ERROR GOTO *MotionError
  TAKEARM
  MOTOR ON

  DO
    GOSUB *Watchdog
    IF G_HOLD <> 0 OR G_ERROR <> 0 THEN
      G_HEAD = G_TAIL                           ' drop what is queued
      G_MOVING = 0
      DELAY 4
    ELSEIF G_TAIL - G_HEAD > 0 THEN
      slot = G_HEAD MOD VF2_DEPTH
      LETJ target = J[10 + slot]
      G_MOVING = 1
      ' Absolute joint move; NEXT returns at once so that holds and the watchdog are checked while
      ' the arm moves.
      DRIVEA (1, JOINT(1, target)), (2, JOINT(2, target)), (3, JOINT(3, target)), (4, JOINT(4, target)), (5, JOINT(5, target)), (6, JOINT(6, target)), NEXT
      DO
        GOSUB *Watchdog
        IF G_HOLD <> 0 OR G_ERROR <> 0 THEN
          HOLD                                  ' decelerate and stop; the target is dropped
          EXIT DO
        END IF
        IF MOTIONCOMPLETE(1) THEN EXIT DO
        DELAY 2
      LOOP
      G_HEAD = G_HEAD + 1
      G_MOVING = 0
    ELSE
      G_MOVING = 0
      DELAY 2
    END IF
  LOOP
END

*Watchdog:
  IF G_STARTED <> 0 AND G_HOLD = 0 AND (TIMER - G_LASTRX) > VF2_WATCHDOG_MS THEN
    G_HOLD = 1
    G_WDPEND = 1
  END IF
  RETURN

*MotionError:
  G_ERROR = ERR
  G_ERRPEND = 1
  G_MOVING = 0
  RESUME NEXT
