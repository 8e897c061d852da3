/* nlgraph model: environment static, property pan; front and back as levels of 0, 1, 5, 30, 160 in; the pan reading and stored values of 0, 1, 20, 160 in; safe distance 5 in */
#define STOPPED 0
#define FORWARD 1
#define BACKWARD 2
#define TURNING 3
#define VEER 4
#define SAFE 5
byte front = 9; byte back = 9; byte pan = 7; byte step;
byte v_left = 1; byte v_right = 1; byte v_meas = 5;
bool m_left, m_right, ball, pan_moved; byte motion = STOPPED; byte pan_dir = 0; byte speed = 50;
bool t_run[1]; bool t_exp[1]; bool coin[1];
short pc = 0; short last_move = -1; byte bound = 0;  /* 3 instructions; bound: see bound_for */
#define READ_AHEAD(x) select(x : 4 .. 9); if :: (x % 2 == 1 && x != 9) -> x = x + 1 :: else -> skip fi
#define READ_SIDE(x) select(x : 4 .. 7); if :: (x % 2 == 1 && x != 7) -> x = x + 1 :: else -> skip fi
inline env_tick() {
  atomic {
    if
    :: motion == FORWARD || motion == VEER -> if :: skip :: front > 4 && front - 2 + (front % 2) >= bound -> front = front - 2 + (front % 2) :: READ_AHEAD(step); if :: step > front -> front = step :: else -> skip fi; step = 0 fi; skip
    :: motion == BACKWARD -> skip; READ_AHEAD(front)
    :: motion == TURNING -> READ_AHEAD(front); skip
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
  atomic { READ_AHEAD(front); READ_SIDE(pan) }  /* the start: any readings */
  printf("@start front=%d back=%d pan=%d motion=%d pan_dir=%d ball=%d\n", front, back, pan, motion, pan_dir, ball);
I0: /* check: if the forward distance is less than 30 inches */
  pc = 0; printf("@inst 0\n");
  if :: (front < 7) -> 
  goto I1;
  :: else -> 
  goto I2;
  fi;
I1: /* run: pan the camera left */
  pc = 1; printf("@inst 1\n");
  if :: pan_dir != 1 -> pan_moved = true :: else -> skip fi;
W1:
  env_tick(); if :: pan_dir == 1 -> skip :: else -> if :: skip :: goto W1 fi fi;
  pan_dir = 1;
  goto I2;
I2: /* get: get the left distance */
  pc = 2; printf("@inst 2\n");
  if :: pan_dir != 1 -> printf("@fail pan 2 left\n"); assert(false) :: else -> skip fi;
  v_left = pan; m_left = true;
  goto FINISHED;
FINISHED: pc = -1; printf("@end\n");
  skip
}
