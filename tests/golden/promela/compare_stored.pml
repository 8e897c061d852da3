/* nlgraph model: environment static, property measured; front and back as levels of 0, 1, 5, 160 in; the pan reading and stored values of 0, 1, 20, 30, 160 in; safe distance 5 in */
#define STOPPED 0
#define FORWARD 1
#define BACKWARD 2
#define TURNING 3
#define VEER 4
#define SAFE 5
byte front = 7; byte back = 7; byte pan = 9; byte step;
byte v_left = 1; byte v_right = 1; byte v_meas = 5;
bool m_left, m_right, ball, pan_moved; byte motion = STOPPED; byte pan_dir = 0; byte speed = 50;
bool t_run[1]; bool t_exp[1]; bool coin[1];
short pc = 0; short last_move = -1; byte bound = 0;  /* 5 instructions; bound: see bound_for */
#define READ_AHEAD(x) select(x : 4 .. 7); if :: (x % 2 == 1 && x != 7) -> x = x + 1 :: else -> skip fi
#define READ_SIDE(x) select(x : 4 .. 9); if :: (x % 2 == 1 && x != 9) -> x = x + 1 :: else -> skip fi
inline env_tick() {
  atomic {
    if
    :: motion == FORWARD || motion == VEER -> skip; skip
    :: motion == BACKWARD -> skip; skip
    :: motion == TURNING -> skip; skip
    :: else -> skip
    fi;
    if :: motion != STOPPED || pan_moved -> READ_SIDE(pan); skip :: else -> skip fi;
    pan_moved = false;
    if :: t_run[0] -> if :: t_exp[0] = true :: skip fi :: else -> skip fi;
    skip
  }
  printf("@tick front=%d back=%d pan=%d motion=%d pan_dir=%d ball=%d\n", front, back, pan, motion, pan_dir, ball);
}
active proctype mission() {
  atomic { READ_SIDE(pan) }  /* the start: any readings */
  printf("@start front=%d back=%d pan=%d motion=%d pan_dir=%d ball=%d\n", front, back, pan, motion, pan_dir, ball);
I0: /* run: pan the camera right */
  pc = 0; printf("@inst 0\n");
  if :: pan_dir != 2 -> pan_moved = true :: else -> skip fi;
W0:
  env_tick(); if :: pan_dir == 2 -> skip :: else -> if :: skip :: goto W0 fi fi;
  pan_dir = 2;
  goto I1;
I1: /* get: get the right distance */
  pc = 1; printf("@inst 1\n");
  v_right = pan; m_right = true;
  goto I2;
I2: /* set: set the measurement value to 30 */
  pc = 2; printf("@inst 2\n");
  v_meas = 7;
  goto I3;
I3: /* check: if the right distance is greater than the measurement value */
  pc = 3; printf("@inst 3\n");
  if :: !m_right -> printf("@fail measured 3 right_distance\n"); assert(false) :: else -> skip fi;
  if :: coin[0] = true :: coin[0] = false fi;
  if :: (v_right > v_meas || ((v_right == v_meas && (v_right % 2) == 0) && coin[0])) -> coin[0] = false; 
  goto I4;
  :: else -> coin[0] = false; 
  goto FINISHED;
  fi;
I4: /* run: turn left */
  pc = 4; printf("@inst 4\n");
  motion = TURNING; last_move = 4; bound = 0;
W4:
  env_tick(); if :: skip :: goto W4 fi;
  motion = STOPPED; bound = 0;
  goto FINISHED;
FINISHED: pc = -1; printf("@end\n");
  skip
}
