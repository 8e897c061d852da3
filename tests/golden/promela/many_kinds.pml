/* nlgraph model: environment free, property safety; front and back as levels of 0, 1, 2, 3, 5, 6, 7, 8, 10, 24.5, 25, 25.5, 29.5, 30, 30.5, 155, 160 in; the pan reading and stored values of 0, 1, 20, 160 in; safe distance 5 in */
#define STOPPED 0
#define FORWARD 1
#define BACKWARD 2
#define TURNING 3
#define VEER 4
#define SAFE 9
byte front = 33; byte back = 33; byte pan = 7; byte step;
byte v_left = 1; byte v_right = 1; byte v_meas = 5;
bool m_left, m_right, ball, pan_moved; byte motion = STOPPED; byte pan_dir = 0; byte speed = 50;
bool t_run[2]; bool t_exp[2]; bool coin[1];
short pc = 0; short last_move = -1; byte bound = 0;  /* 10 instructions; bound: see bound_for */
#define READ_AHEAD(x) select(x : 4 .. 33); if :: (x % 2 == 1 && x != 33) -> x = x + 1 :: else -> skip fi
#define READ_SIDE(x) select(x : 4 .. 7); if :: (x % 2 == 1 && x != 7) -> x = x + 1 :: else -> skip fi
inline env_tick() {
  atomic {
    READ_AHEAD(front); READ_AHEAD(back); skip; if :: ball = true :: ball = false fi;
    pan_moved = false;
    if :: t_run[0] -> if :: t_exp[0] = true :: skip fi :: else -> skip fi;
    if :: t_run[1] -> if :: t_exp[1] = true :: skip fi :: else -> skip fi;
    skip
  }
  printf("@tick front=%d back=%d pan=%d motion=%d pan_dir=%d ball=%d\n", front, back, pan, motion, pan_dir, ball);
  if :: (motion == FORWARD || motion == VEER) && front < SAFE -> printf("@fail safety %d front\n", last_move); assert(false)
  :: motion == BACKWARD && back < SAFE -> printf("@fail safety %d back\n", last_move); assert(false)
  :: else -> skip fi;
}
active proctype mission() {
  atomic { READ_AHEAD(front); READ_AHEAD(back); if :: ball = true :: ball = false fi }  /* the start: any readings */
  printf("@start front=%d back=%d pan=%d motion=%d pan_dir=%d ball=%d\n", front, back, pan, motion, pan_dir, ball);
I0: /* run: for 5 seconds, move forward */
  pc = 0; printf("@inst 0\n");
  t_run[0] = true; t_exp[0] = false;
  goto I1;
I1: /* loop: for 5 seconds, move forward */
  pc = 1; printf("@inst 1\n");
  if :: (t_exp[0] == false) -> 
  goto I2;
  :: else -> 
  goto I3;
  fi;
I2: /* run: move forward */
  pc = 2; printf("@inst 2\n");
  motion = FORWARD; last_move = 2; bound = 0;
  env_tick(); goto I1;
I3: /* run: for 5 seconds, move forward */
  pc = 3; printf("@inst 3\n");
  motion = STOPPED; last_move = 3; bound = 0;
W3:
  env_tick(); if :: skip :: goto W3 fi;
  goto I4;
I4: /* check: if the camera sees the orange ball and the forward distance is equal to 30 inches */
  pc = 4; printf("@inst 4\n");
  if :: ((ball == true) && (front > 25 && front < 29)) -> 
  goto I5;
  :: else -> 
  goto I6;
  fi;
I5: /* run: move backward 5 inches */
  pc = 5; printf("@inst 5\n");
  motion = BACKWARD; last_move = 5; bound = 0;
  if :: back == 0 -> bound = 0 :: back == 2 -> bound = 0 :: back == 4 -> bound = 0 :: back == 6 -> bound = 0 :: back == 8 -> bound = 0 :: back == 10 -> bound = 0 :: back == 12 -> bound = 4 :: back == 14 -> bound = 6 :: back == 16 -> bound = 8 :: back == 18 -> bound = 10 :: back == 20 -> bound = 18 :: back == 22 -> bound = 18 :: back == 24 -> bound = 18 :: back == 26 -> bound = 20 :: back == 28 -> bound = 22 :: back == 30 -> bound = 24 :: back == 32 -> bound = 30 :: back == 33 -> bound = 32 :: back == 34 -> bound = 32 :: else -> bound = 0 fi;
W5:
  env_tick(); if :: skip :: goto W5 fi;
  motion = STOPPED; bound = 0;
  goto I6;
I6: /* set: set the speed of the car to 30 */
  pc = 6; printf("@inst 6\n");
  speed = 30;
  goto I7;
I7: /* check: if the speed is less than 40 or the back distance is less than 10 inches */
  pc = 7; printf("@inst 7\n");
  if :: ((speed < 40) || (back < 17)) -> 
  goto I8;
  :: else -> 
  goto I9;
  fi;
I8: /* run: stop */
  pc = 8; printf("@inst 8\n");
  motion = STOPPED; last_move = 8; bound = 0;
W8:
  env_tick(); if :: skip :: goto W8 fi;
  goto I9;
I9: /* run: wait 2 seconds */
  pc = 9; printf("@inst 9\n");
W9:
  env_tick(); if :: skip :: goto W9 fi;
  goto FINISHED;
FINISHED: pc = -1; printf("@end\n");
  skip
}
