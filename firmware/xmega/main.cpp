// eBug firmware entry point: the XMEGA board under the portable application.
#include "board.h"
#include "ebug/firmware/app.h"

namespace {
ebug::firmware::App g_app;  // static storage: the whole application state, no heap
}  // namespace

int main() {
  ebug::firmware::app_init(&g_app, &ebug::firmware::xmega_board_init());
  for (;;) {
    ebug::firmware::app_poll(&g_app);
  }
}
