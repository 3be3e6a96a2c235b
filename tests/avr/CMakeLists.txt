# AVR image checks: added with the core's AVR proof image.
