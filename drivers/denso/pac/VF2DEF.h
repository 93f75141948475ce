' vf2 robot program — shared definitions (vf2 line protocol v1, drivers/denso/PROTOCOL.md).
' Included by VF2LINK.pac (communication task) and VF2MOT.pac (motion task).
'
' Global variables used (raise their counts in the controller's variable settings if needed):
'   I[10] .. I[22]                      integers, see the G_ names below
'   J[10] .. J[10 + VF2_DEPTH - 1]      the command buffer (a ring of joint targets)
'
' The ring has one writer per index: VF2LINK only advances G_TAIL, VF2MOT only advances G_HEAD, so
' the two tasks never race on the same variable. Queued = G_TAIL - G_HEAD. A hold is a request
' (G_HOLD) that VF2MOT carries out by stopping and setting G_HEAD = G_TAIL. G_HOLD has two writers
' (VF2LINK: $H sets, $J clears; VF2MOT: the watchdog sets); the last write wins, which is the
' intended order of events in every case (a $J after a watchdog hold resumes).

#define VF2_DEPTH        16      ' command buffer depth; 1 = each new target replaces the last (closed loop)
#define VF2_WATCHDOG_MS  500     ' hold when no valid frame arrives for this long
#define VF2_LEN_J        65      ' frame lengths without the CR (LINEINPUT strips the delimiter)
#define VF2_LEN_Q        11
#define VF2_LEN_H        11
#define VF2_LEN_V        15
#define VF2_LEN_P        11      ' v1.1: flange pose request

' Status flags of $S
#define FLG_SERVO        &H0001
#define FLG_ESTOP        &H0002
#define FLG_MOVING       &H0004
#define FLG_ERROR        &H0008
#define FLG_HOLDING      &H0010
#define FLG_FULL         &H0020

' Robot program error codes (DENSO's own codes pass through unchanged)
#define CODE_RANGE       &H0F000001
#define CODE_WATCHDOG    &H0F000002

' Joint range in degrees (VM-6083, DESIGN §5; check against the controller's software limits on site)
#define J1_MIN -170
#define J1_MAX  170
#define J2_MIN -100
#define J2_MAX  100
#define J3_MIN  -70
#define J3_MAX  160
#define J4_MIN  -90
#define J4_MAX   90
#define J5_MIN  -90
#define J5_MAX   90
#define J6_MIN -180
#define J6_MAX  180

' Global integer slots
#define G_HEAD      I[10]   ' targets consumed by VF2MOT (written by VF2MOT only)
#define G_TAIL      I[11]   ' targets queued by VF2LINK (written by VF2LINK only)
#define G_HOLD      I[12]   ' 1 = hold requested/active ($H or watchdog); a $J clears it
#define G_FULL      I[13]   ' 1 = the last $J replaced the newest queued target
#define G_LASTRX    I[14]   ' TIMER (ms) of the last valid frame
#define G_LASTSEQ   I[15]   ' sequence number of the last $J
#define G_ERROR     I[16]   ' controller error code, 0 = none (cleared on the pendant: set 0)
#define G_ERRPEND   I[17]   ' 1 = G_ERROR not yet reported with $E
#define G_STARTED   I[18]   ' 1 = a valid frame has been received since start
#define G_WDPEND    I[19]   ' 1 = a watchdog hold not yet reported with $E
#define G_BADFRAMES I[20]   ' malformed frames dropped (diagnostics on the pendant)
#define G_MOVING    I[21]   ' 1 = VF2MOT is executing a target
