/* nlgraph model: environment static, property ltl; front and back as levels of 0, 1, 5, 160 in; the pan reading and stored values of 0, 1, 20, 160 in; safe distance 5 in */
#define STOPPED 0
#define FORWARD 1
#define BACKWARD 2
#define TURNING 3
#define VEER 4
#define SAFE 5
byte front = 7; byte back = 7; byte pan = 7; byte step;
byte v_left = 1; byte v_right = 1; byte v_meas = 5;
bool m_left, m_right, ball, pan_moved; byte motion = STOPPED; byte pan_dir = 0; byte speed = 50;
bool t_run[1]; bool t_exp[1]; bool coin[1];
short pc = 0; short last_move = -1; byte bound = 0;  /* 2 instructions; bound: see bound_for */
bool seen_ended, seen_ball_tested, seen_ball_tested_seen;
bool waiting, tested_ball, saw_ball, timer_pending; byte waited;
#define READ_AHEAD(x) select(x : 4 .. 7); if :: (x % 2 == 1 && x != 7) -> x = x + 1 :: else -> skip fi
#define READ_SIDE(x) select(x : 4 .. 7); if :: (x % 2 == 1 && x != 7) -> x = x + 1 :: else -> skip fi
inline env_tick() {
  atomic {
    if
    :: motion == FORWARD || motion == VEER -> skip; skip
    :: motion == BACKWARD -> skip; skip
    :: motion == TURNING -> skip; skip
    :: else -> skip
    fi;
    if :: motion != STOPPED || pan_moved -> skip; if :: ball = true :: ball = false fi :: else -> skip fi;
    pan_moved = false;
    if :: t_run[0] -> if :: t_exp[0] = true :: skip fi :: else -> skip fi;
    skip
  }
  printf("@tick front=%d back=%d pan=%d motion=%d pan_dir=%d ball=%d\n", front, back, pan, motion, pan_dir, ball);
  atomic { seen_ended = (pc == -1); seen_ball_tested = (tested_ball); seen_ball_tested_seen = (saw_ball); tested_ball = false; saw_ball = false }
}
#define ended seen_ended
#define ball_tested seen_ball_tested
#define ball_tested_seen seen_ball_tested_seen
ltl user { ((([]<> ball_tested) -> ([]<> ball_tested_seen))) -> <> ended }
active proctype mission() {
  atomic { if :: ball = true :: ball = false fi }  /* the start: any readings */
  printf("@start front=%d back=%d pan=%d motion=%d pan_dir=%d ball=%d\n", front, back, pan, motion, pan_dir, ball);
I0: /* loop: while the camera cannot see the orange ball, turn the car right 5 degrees */
  pc = 0; printf("@inst 0\n");
  tested_ball = true; if :: ball -> saw_ball = true :: else -> skip fi;
  if :: (ball == false) -> 
  goto I1;
  :: else -> 
  goto FINISHED;
  fi;
I1: /* run: turn the car right 5 degrees */
  pc = 1; printf("@inst 1\n");
  motion = TURNING; last_move = 1; bound = 0;
  waited = 0;
W1:
  env_tick(); if :: skip :: waited < 3 -> waited++; goto W1 fi;
  waited = 0;
  motion = STOPPED; bound = 0;
  goto I0;
FINISHED: pc = -1; printf("@end\n");
  do :: env_tick() od  /* the program has ended; time goes on */
}
